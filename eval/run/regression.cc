#include "run/regression.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace dualpick::eval {

using nlohmann::json;

namespace {

double logChoose(int n, int k) {
  return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
}

[[noreturn]] void bad(const std::string& file, const std::string& field, const std::string& what) {
  throw std::invalid_argument(file + ": field '" + field + "': " + what);
}

int getCount(const json& j, const std::string& key, const std::string& file, const std::string& field) {
  if (!j.contains(key)) bad(file, field + key, "missing");
  const json& v = j[key];
  if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > (1 << 30))
    bad(file, field + key, "expected a count, got " + v.dump());
  return v.get<int>();
}

// k of n from `count_key`, or from `rate_key` x n when only the rate is stored.
int getSuccesses(const json& j, const char* count_key, const char* rate_key, int n, const std::string& file,
                 const std::string& field) {
  if (j.contains(count_key)) {
    const int k = getCount(j, count_key, file, field);
    if (k > n) bad(file, field + count_key, std::to_string(k) + " is more than the " + std::to_string(n) + " trials");
    return k;
  }
  if (!j.contains(rate_key)) bad(file, field + count_key, "missing (and no " + std::string(rate_key) + ")");
  const json& r = j[rate_key];
  if (n == 0 && r.is_null()) return 0;
  if (!r.is_number() || r.get<double>() < 0 || r.get<double>() > 1)
    bad(file, field + rate_key, "expected a rate in [0, 1], got " + r.dump());
  const double k = r.get<double>() * n;
  if (std::abs(k - std::round(k)) > 1e-6 * std::max(1, n))
    bad(file, field + rate_key, r.dump() + " x " + std::to_string(n) + " trials is not a whole number of successes");
  return static_cast<int>(std::lround(k));
}

void addRows(RegressionResult& out, const std::string& scope, const json& b, const std::string& bname,
             const std::string& bfield, const json& c, const std::string& cname, const std::string& cfield) {
  const int bn = getCount(b, "trials", bname, bfield), cn = getCount(c, "trials", cname, cfield);
  const double alpha = 1.0 - out.confidence;
  static const std::tuple<const char*, const char*, const char*> kMetrics[] = {
      {"success", "successes", "success_rate"}, {"functional", "functional_successes", "functional_success_rate"}};
  for (const auto& [metric, count_key, rate_key] : kMetrics) {
    RegressionRow row;
    row.scope = scope;
    row.metric = metric;
    row.base_n = bn;
    row.new_n = cn;
    row.base_k = getSuccesses(b, count_key, rate_key, bn, bname, bfield);
    row.new_k = getSuccesses(c, count_key, rate_key, cn, cname, cfield);
    row.p_value = fisherOneSidedLower(row.base_k, bn, row.new_k, cn);
    row.verdict = (bn == 0 || cn == 0) ? Verdict::kNoData : row.p_value < alpha ? Verdict::kDrop : Verdict::kOk;
    out.rows.push_back(row);
  }
}

const json& perInstance(const json& s, const std::string& file) {
  if (!s.contains("per_instance")) bad(file, "per_instance", "missing");
  if (!s["per_instance"].is_object()) bad(file, "per_instance", "expected an object");
  return s["per_instance"];
}

}  // namespace

double fisherOneSidedLower(int k_base, int n_base, int k_new, int n_new) {
  if (n_base < 0 || n_new < 0 || k_base < 0 || k_new < 0 || k_base > n_base || k_new > n_new)
    throw std::invalid_argument("fisherOneSidedLower: counts out of range");
  if (n_base == 0 || n_new == 0) return 1.0;
  const int n = n_base + n_new, k = k_base + k_new;
  const double log_total = logChoose(n, n_new);
  double p = 0;
  for (int x = std::max(0, n_new - (n - k)); x <= k_new; ++x)
    p += std::exp(logChoose(k, x) + logChoose(n - k, n_new - x) - log_total);
  return std::min(1.0, p);
}

bool RegressionResult::drop() const {
  return std::any_of(rows.begin(), rows.end(), [](const RegressionRow& r) { return r.verdict == Verdict::kDrop; });
}

json loadSummary(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read '" + path + "'");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::invalid_argument(path + ": not JSON: " + e.what());
  }
}

RegressionResult compareSummaries(const json& b, const std::string& bname, const json& c, const std::string& cname,
                                  double confidence) {
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("--confidence " + std::to_string(confidence) + ": must lie in (0, 1), e.g. 0.95");
  for (const auto* f : {&b, &c}) {
    const std::string& name = f == &b ? bname : cname;
    if (!f->is_object()) throw std::invalid_argument(name + ": expected a summary object");
    if (!f->contains("scenario") || !(*f)["scenario"].is_string()) bad(name, "scenario", "missing or not a string");
  }
  RegressionResult out;
  out.confidence = confidence;
  out.scenario = b["scenario"].get<std::string>();
  if (c["scenario"] != b["scenario"])
    bad(cname, "scenario", c["scenario"].dump() + " is not the baseline's " + b["scenario"].dump() + " (" + bname + ")");
  addRows(out, "overall", b, bname, "", c, cname, "");
  const json &bi = perInstance(b, bname), &ci = perInstance(c, cname);
  for (const auto& [name, inst] : bi.items()) {
    if (!ci.contains(name)) {
      out.notes.push_back("instance '" + name + "' is only in the baseline " + bname);
      continue;
    }
    addRows(out, name, inst, bname, "per_instance." + name + ".", ci[name], cname, "per_instance." + name + ".");
  }
  for (const auto& [name, inst] : ci.items())
    if (!bi.contains(name)) out.notes.push_back("instance '" + name + "' is only in the new " + cname);
  return out;
}

std::string formatRegression(const RegressionResult& r) {
  std::size_t w = std::string("scope").size();
  for (const auto& row : r.rows) w = std::max(w, row.scope.size());
  std::ostringstream os;
  char buf[256];
  std::snprintf(buf, sizeof buf, "scenario %s: one-sided Fisher exact test, drop when p < %.3g (confidence %.3g)\n",
                r.scenario.c_str(), 1 - r.confidence, r.confidence);
  os << buf;
  std::snprintf(buf, sizeof buf, "%-*s  %-10s  %9s  %9s  %8s  %s\n", static_cast<int>(w), "scope", "metric",
                "baseline", "new", "p", "verdict");
  os << buf;
  for (const auto& row : r.rows) {
    const std::string bk = std::to_string(row.base_k) + "/" + std::to_string(row.base_n);
    const std::string nk = std::to_string(row.new_k) + "/" + std::to_string(row.new_n);
    const char* verdict = row.verdict == Verdict::kDrop ? "DROP" : row.verdict == Verdict::kOk ? "ok" : "no data";
    std::snprintf(buf, sizeof buf, "%-*s  %-10s  %9s  %9s  %8.2g  %s\n", static_cast<int>(w), row.scope.c_str(),
                  row.metric.c_str(), bk.c_str(), nk.c_str(), row.p_value, verdict);
    os << buf;
  }
  for (const auto& n : r.notes) os << "note: " << n << "\n";
  os << (r.drop() ? "result: significant drop\n" : "result: no significant drop\n");
  return os.str();
}

}  // namespace dualpick::eval
