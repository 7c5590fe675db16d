// The Markdown tables that the README and the models' READMEs publish, made from the committed
// result files under results/ (never typed by hand), and the generated blocks that hold them:
//   <!-- results:NAME -->
//   ...table NAME, rewritten by `dualpick report readme`...
//   <!-- /results:NAME -->
// Free functions; thread-safe.
#pragma once

#include <string>
#include <vector>

namespace dualpick::eval {

// One plug-in entry per table: names come from here, nowhere else.
struct ResultsTable {
  const char* name;
  const char* help;
  // The table's Markdown from RESULTS_DIR (ends with a newline). Throws std::invalid_argument
  // naming the file and the field when a result file is missing or lacks what the table needs.
  std::string (*make)(const std::string& results_dir);
};
const std::vector<ResultsTable>& resultsTables();

// `text` (the contents of `file`, named in errors) with every generated block's contents replaced
// by its table. Throws std::invalid_argument naming the file and line of an unknown table, a block
// opened twice or never closed, or a closing marker without its opening one.
std::string fillResultsBlocks(const std::string& text, const std::string& file, const std::string& results_dir);

// The names of the blocks `text` holds, in order (the same errors as fillResultsBlocks).
std::vector<std::string> resultsBlocks(const std::string& text, const std::string& file);

}  // namespace dualpick::eval
