// dualpick report: the README's and the models' READMEs' results tables, made from results/.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "commands/commands.h"
#include "results/results_tables.h"
#include "run/files.h"

namespace dualpick::eval {

namespace {

namespace fs = std::filesystem;

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}


// README.md, docs/results.md and every models/*/README.md under `root` (those that exist).
std::vector<std::string> defaultFiles(const std::string& root) {
  std::vector<std::string> files;
  for (const char* f : {"README.md", "docs/results.md"})
    if (fs::exists(fs::path(root) / f)) files.push_back((fs::path(root) / f).string());
  std::vector<std::string> models;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(root) / "models", ec))
    if (fs::exists(e.path() / "README.md")) models.push_back((e.path() / "README.md").string());
  std::sort(models.begin(), models.end());
  files.insert(files.end(), models.begin(), models.end());
  return files;
}

struct ReadmeArgs {
  std::vector<std::string> files;
  std::string root = ".";
  std::string results;  // default ROOT/results
  bool check = false;
};

struct TablesArgs {
  std::string results = "results";
  std::vector<std::string> names;
};

}  // namespace

Runner setupReport(CLI::App& app) {
  app.require_subcommand(1);
  auto readme = std::make_shared<ReadmeArgs>();
  CLI::App* r = app.add_subcommand("readme", "Rewrite the results blocks (<!-- results:NAME -->) of the READMEs from results/");
  r->add_option("files", readme->files, "Markdown files (default: ROOT/README.md, ROOT/docs/results.md, ROOT/models/*/README.md)")
      ->check(CLI::ExistingFile);
  r->add_option("--root", readme->root, "The project's folder")->check(CLI::ExistingDirectory);
  r->add_option("--results", readme->results, "Result files to read (default: ROOT/results)")->check(CLI::ExistingDirectory);
  r->add_flag("--check", readme->check, "Write nothing; exit 1 when a file's blocks differ from what results/ gives");

  auto tables = std::make_shared<TablesArgs>();
  std::string names;
  for (const auto& t : resultsTables()) names += std::string(names.empty() ? "" : ", ") + t.name;
  CLI::App* t = app.add_subcommand("tables", "Print results tables as Markdown (e.g. of a reproduce.sh --quick run)");
  t->add_option("--results", tables->results, "Result files to read")->check(CLI::ExistingDirectory);
  t->add_option("names", tables->names, "Tables to print (default: all of " + names + ")");

  return [readme, t, tables, names]() {
    if (t->parsed()) {
      for (const auto& n : tables->names)
        if (std::none_of(resultsTables().begin(), resultsTables().end(), [&](const auto& table) { return n == table.name; }))
          throw std::invalid_argument("report tables: unknown table '" + n + "' (tables: " + names + ")");
      for (const auto& table : resultsTables()) {
        if (!tables->names.empty() && std::find(tables->names.begin(), tables->names.end(), table.name) == tables->names.end())
          continue;
        std::cout << "## " << table.name << "\n\n" << table.make(tables->results) << "\n";
      }
      return 0;
    }
    const std::string results = readme->results.empty() ? (fs::path(readme->root) / "results").string() : readme->results;
    const std::vector<std::string> files = readme->files.empty() ? defaultFiles(readme->root) : readme->files;
    int stale = 0;
    for (const auto& file : files) {
      const std::string text = readText(file);
      if (resultsBlocks(text, file).empty()) continue;
      const std::string filled = fillResultsBlocks(text, file, results);
      if (filled == text) {
        spdlog::info("{}: up to date with {}", file, results);
        continue;
      }
      if (readme->check) {
        spdlog::error("{}: its results tables differ from what {} gives (run: dualpick report readme)", file, results);
        ++stale;
      } else {
        writeFileAtomically(file, filled);
        spdlog::info("{}: results tables rewritten from {}", file, results);
      }
    }
    return stale ? 1 : 0;
  };
}

}  // namespace dualpick::eval
