#include "common/sweep/internal/report_groups.h"

#include <algorithm>
#include <set>

#include "common/config/tables.h"
#include "common/eval/summary.h"
#include "common/sweep/stats.h"

namespace dcada::sweep::internal {
namespace {

// the names found, those of the config table first in its order, then the others by name
std::vector<std::string> Ordered(std::set<std::string> found,
                                 const std::vector<std::string>& canonical) {
  std::vector<std::string> out;
  for (const std::string& c : canonical) {
    if (found.erase(c) > 0) out.push_back(c);
  }
  out.insert(out.end(), found.begin(), found.end());
  return out;
}

std::vector<double> Values(const Group* g, const Getter& get) {
  std::vector<double> v;
  if (g == nullptr) return v;
  for (const RunRecord* r : *g) {
    if (const auto x = get(*r)) v.push_back(*x);
  }
  return v;
}

}  // namespace

Index::Index(const std::vector<RunRecord>& runs) : runs_(&runs) {
  std::set<std::string> envs, levels, methods, ablations, stresses;
  for (const RunRecord& r : runs) {
    const RunSpec& s = r.spec;
    groups_[Key{s.env, s.level, s.method, s.ablation, s.stress}].push_back(&r);
    envs.insert(s.env);
    levels.insert(s.level);
    methods.insert(s.method);
    ablations.insert(s.ablation);
    stresses.insert(s.stress);
  }
  for (auto& [key, group] : groups_) {
    std::sort(group.begin(), group.end(),
              [](const RunRecord* a, const RunRecord* b) { return a->spec.seed < b->spec.seed; });
  }
  envs_ = Ordered(envs, config::EnvNames());
  levels_ = Ordered(levels, config::LevelNames());
  methods_ = Ordered(methods, config::MethodNames());
  ablations_ = Ordered(ablations, config::AblationNames());
  stresses_ = Ordered(stresses, config::StressNames());
}

const Group* Index::Find(const std::string& env, const std::string& level,
                         const std::string& method, const std::string& ablation,
                         const std::string& stress) const {
  const auto it = groups_.find(Key{env, level, method, ablation, stress});
  return it == groups_.end() ? nullptr : &it->second;
}

std::optional<Cell> Aggregate(const Group* g, const Getter& get) {
  const std::vector<double> v = Values(g, get);
  if (v.empty()) return std::nullopt;
  const eval::MeanStd ms = eval::ComputeMeanStd(v);
  return Cell{v.size(), ms.mean, ms.std};
}

std::string Num(double v) { return Fixed(v, 6); }
std::string Num(std::size_t v) { return std::to_string(v); }

// "12.34 ± 1.23", "12.34 (n=1)"; with " (n=K)" when the table's cells differ in n
std::string CellText(const std::optional<Cell>& c, int decimals, double scale, bool with_n) {
  if (!c) return "–";
  std::string text = Fixed(c->mean * scale, decimals);
  if (c->n > 1) text.append(" ± ").append(Fixed(c->std * scale, decimals));
  if (with_n || c->n == 1) text.append(" (n=").append(std::to_string(c->n)).append(")");
  return text;
}

Table CellTable(std::string name, std::vector<std::string> header, const std::vector<CellRow>& rows,
                int decimals, double scale, const std::string& what) {
  std::set<std::size_t> ns;
  for (const CellRow& r : rows) {
    for (const auto& c : r.cells) {
      if (c) ns.insert(c->n);
    }
  }
  const bool uniform = ns.size() <= 1;
  Table t{std::move(name), what, std::move(header), {}};
  if (uniform && !ns.empty()) {
    t.caption.append(": mean ± std over ").append(std::to_string(*ns.begin())).append(" seeds");
  } else {
    t.caption.append(": mean ± std over the seeds (n) of each cell");
  }
  for (const CellRow& r : rows) {
    std::vector<std::string> row = r.lead;
    for (const auto& c : r.cells) row.push_back(CellText(c, decimals, scale, !uniform));
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::optional<double> Reward(const RunRecord& r) { return r.mean_reward; }
std::optional<double> Success(const RunRecord& r) { return r.success_rate; }
std::optional<double> Progress(const RunRecord& r) { return r.mean_progress; }
std::optional<double> Episodes(const RunRecord& r) { return static_cast<double>(r.episodes); }
std::optional<double> Accepted(const RunRecord& r) {
  return static_cast<double>(r.accepted_updates);
}

std::string Variant(const std::string& method, const std::string& ablation) {
  std::string v = method;
  if (ablation != kNone) v.append("-").append(ablation);
  return v;
}

// the seed-paired differences a - b of a value
std::vector<double> PairedDiffs(const Group* a, const Group* b, const Getter& get) {
  std::vector<double> diffs;
  if (a == nullptr || b == nullptr) return diffs;
  for (const RunRecord* ra : *a) {
    const auto va = get(*ra);
    if (!va) continue;
    for (const RunRecord* rb : *b) {
      if (rb->spec.seed != ra->spec.seed) continue;
      if (const auto vb = get(*rb)) diffs.push_back(*va - *vb);
    }
  }
  return diffs;
}

// "1.23 [0.45, 2.01] *" (* when the interval excludes 0); "1.23 (n=1)" for one pair
std::string ContrastText(const std::vector<double>& diffs, double confidence, int decimals,
                         double scale) {
  if (diffs.empty()) return "–";
  const auto ci = TInterval(diffs, confidence);
  if (!ci) return Fixed(diffs.front() * scale, decimals) + " (n=1)";
  std::string text = Fixed(ci->mean * scale, decimals);
  text.append(" [")
      .append(Fixed(ci->lo * scale, decimals))
      .append(", ")
      .append(Fixed(ci->hi * scale, decimals))
      .append("]");
  if (ci->lo > 0.0 || ci->hi < 0.0) text.append(" *");
  return text;
}

// CSV cells n, mean, lo, hi of a contrast (lo, hi empty for fewer than two pairs)
std::vector<std::string> ContrastCsv(const std::vector<double>& diffs, double confidence) {
  if (diffs.empty()) return {"0", "", "", ""};
  const auto ci = TInterval(diffs, confidence);
  if (!ci) return {"1", Num(diffs.front()), "", ""};
  return {Num(ci->n), Num(ci->mean), Num(ci->lo), Num(ci->hi)};
}

std::string Percent(double confidence) { return Fixed(confidence * 100.0, 0) + "%"; }

// "Δ reward [95% CI]"
std::string CiHeader(const std::string& what, const std::string& conf) {
  return std::string(what).append(" [").append(conf).append(" CI]");
}

void AddCsvCell(std::vector<std::string>* row, const std::optional<Cell>& c) {
  row->push_back(c ? Num(c->n) : "0");
  row->push_back(c ? Num(c->mean) : "");
  row->push_back(c ? Num(c->std) : "");
}

}  // namespace dcada::sweep::internal
