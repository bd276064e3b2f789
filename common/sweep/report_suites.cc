// the sections of the targeted suites and the bookkeeping: seed-paired contrasts, ablations,
// stress conditions, runtime and scalar feedback, and the list of runs
#include <algorithm>
#include <set>

#include "common/eval/summary.h"
#include "common/sweep/internal/report_groups.h"
#include "common/sweep/stats.h"

namespace dcada::sweep::internal {

// DC-Ada minus each baseline, paired by seed, per level and stress condition
void AddContrasts(const Index& ix, const ReportSettings& settings, Report* report) {
  const std::string conf = Percent(settings.confidence);
  Section section{"Seed-paired contrasts: DC-Ada minus each baseline", {}, {}};
  section.paragraphs.push_back(
      std::string("Per seed, DC-Ada's run minus the baseline's run of the same environment, "
                  "level, stress condition and seed; mean difference and ")
          .append(conf)
          .append(" Student t-interval over the pairs (n - 1 degrees of freedom). * marks an "
                  "interval that excludes 0. Success differences are in percentage points."));
  Table csv{"contrasts",
            "",
            {"env", "level", "stress", "baseline", "metric", "n", "mean", "lo", "hi"},
            {}};
  for (const std::string& env : ix.envs()) {
    Table md{env,
             "",
             {"level", "stress", "baseline", "pairs", CiHeader("Δ reward", conf),
              CiHeader("Δ success, pp", conf)},
             {}};
    for (const std::string& level : ix.levels()) {
      for (const std::string& stress : ix.stresses()) {
        const Group* ours = ix.Find(env, level, kProposed, kNone, stress);
        if (ours == nullptr) continue;
        for (const std::string& base : ix.methods()) {
          if (base == kProposed) continue;
          const Group* theirs = ix.Find(env, level, base, kNone, stress);
          if (theirs == nullptr) continue;
          const auto dr = PairedDiffs(ours, theirs, Reward);
          const auto ds = PairedDiffs(ours, theirs, Success);
          md.rows.push_back({level, stress, base, std::to_string(dr.size()),
                             ContrastText(dr, settings.confidence, 2, 1.0),
                             ContrastText(ds, settings.confidence, 1, 100.0)});
          for (const auto& [metric, diffs] : {std::pair{"reward", dr}, std::pair{"success", ds}}) {
            std::vector<std::string> line{env, level, stress, base, metric};
            for (std::string& cell : ContrastCsv(diffs, settings.confidence)) {
              line.push_back(std::move(cell));
            }
            csv.rows.push_back(std::move(line));
          }
        }
      }
    }
    if (!md.rows.empty()) section.tables.push_back(std::move(md));
  }
  if (section.tables.empty()) return;
  report->sections.push_back(std::move(section));
  report->csv.push_back(std::move(csv));
}

// DC-Ada's design ablations at H3, clean, against the full method
void AddAblations(const Index& ix, const ReportSettings& settings, Report* report) {
  const std::string conf = Percent(settings.confidence);
  Section section{"H3 design ablations of DC-Ada (clean)", {}, {}};
  section.paragraphs.push_back(
      std::string("Δ columns: the ablation minus full DC-Ada, paired by seed, with ")
          .append(conf)
          .append(" t-intervals (* excludes 0). The full row is over the seeds the variants ran "
                  "(so every row has the same seeds). accepted/run: accepted updates summed over "
                  "the four robots."));
  Table csv{"ablations",
            "",
            {"env", "ablation", "n", "episodes_mean", "reward_mean", "reward_std", "success_mean",
             "success_std", "accepted_mean", "delta_reward_n", "delta_reward_mean",
             "delta_reward_lo", "delta_reward_hi"},
            {}};
  bool any_ablation = false;
  for (const std::string& env : ix.envs()) {
    // the full method over the seeds of the variants (a ten-seed check may hold more)
    std::set<std::uint64_t> variant_seeds;
    for (const std::string& ablation : ix.ablations()) {
      const Group* g = ix.Find(env, kTargetLevel, kProposed, ablation, kClean);
      if (g == nullptr || ablation == kNone) continue;
      for (const RunRecord* r : *g) variant_seeds.insert(r->spec.seed);
    }
    Group full_on_variant_seeds;
    if (const Group* all = ix.Find(env, kTargetLevel, kProposed, kNone, kClean)) {
      for (const RunRecord* r : *all) {
        if (variant_seeds.empty() || variant_seeds.count(r->spec.seed) > 0) {
          full_on_variant_seeds.push_back(r);
        }
      }
    }
    const Group* full = full_on_variant_seeds.empty() ? nullptr : &full_on_variant_seeds;
    Table md{env,
             "",
             {"variant", "seeds", "episodes/run", "reward", "success (%)", "accepted/run",
              CiHeader("Δ reward", conf), CiHeader("Δ success, pp", conf)},
             {}};
    for (const std::string& ablation : ix.ablations()) {
      const bool is_full = ablation == kNone;
      const Group* g = is_full ? full : ix.Find(env, kTargetLevel, kProposed, ablation, kClean);
      if (g == nullptr) continue;
      any_ablation = any_ablation || !is_full;
      const auto episodes = Aggregate(g, Episodes);
      const auto accepted = Aggregate(g, Accepted);
      const auto dr = is_full ? std::vector<double>{} : PairedDiffs(g, full, Reward);
      const auto ds = is_full ? std::vector<double>{} : PairedDiffs(g, full, Success);
      md.rows.push_back({is_full ? "full" : ablation, std::to_string(g->size()),
                         episodes ? Fixed(episodes->mean, 1) : "–",
                         CellText(Aggregate(g, Reward), 2, 1.0, false),
                         CellText(Aggregate(g, Success), 1, 100.0, false),
                         accepted ? Fixed(accepted->mean, 1) : "–",
                         is_full ? "" : ContrastText(dr, settings.confidence, 2, 1.0),
                         is_full ? "" : ContrastText(ds, settings.confidence, 1, 100.0)});
      std::vector<std::string> line{env, ablation, Num(g->size()),
                                    episodes ? Num(episodes->mean) : ""};
      for (const auto& c : {Aggregate(g, Reward), Aggregate(g, Success)}) {
        line.push_back(c ? Num(c->mean) : "");
        line.push_back(c ? Num(c->std) : "");
      }
      line.push_back(accepted ? Num(accepted->mean) : "");
      for (std::string& cell : ContrastCsv(dr, settings.confidence)) {
        line.push_back(std::move(cell));
      }
      csv.rows.push_back(std::move(line));
    }
    if (!md.rows.empty()) section.tables.push_back(std::move(md));
  }
  if (!any_ablation) return;
  report->sections.push_back(std::move(section));
  report->csv.push_back(std::move(csv));
}

// H3 under each observation-stress condition
void AddStress(const Index& ix, Report* report) {
  const auto& stresses = ix.stresses();
  if (std::none_of(stresses.begin(), stresses.end(),
                   [](const std::string& s) { return s != kClean; })) {
    return;
  }
  Section section{"H3 observation stress", {}, {}};
  Table csv{
      "stress",
      "",
      {"env", "method", "stress", "n", "reward_mean", "reward_std", "success_mean", "success_std"},
      {}};
  for (const std::string& env : ix.envs()) {
    std::vector<CellRow> reward_rows, success_rows;
    for (const std::string& method : ix.methods()) {
      CellRow rr{{method}, {}}, sr{{method}, {}};
      int stressed = 0;
      for (const std::string& stress : ix.stresses()) {
        const Group* g = ix.Find(env, kTargetLevel, method, kNone, stress);
        if (g != nullptr && stress != kClean) ++stressed;
        rr.cells.push_back(Aggregate(g, Reward));
        sr.cells.push_back(Aggregate(g, Success));
        if (g == nullptr) continue;
        std::vector<std::string> line{env, method, stress};
        const auto r = Aggregate(g, Reward);
        const auto s = Aggregate(g, Success);
        line.push_back(Num(g->size()));
        line.insert(line.end(), {r ? Num(r->mean) : "", r ? Num(r->std) : "", s ? Num(s->mean) : "",
                                 s ? Num(s->std) : ""});
        csv.rows.push_back(std::move(line));
      }
      if (stressed == 0) continue;
      reward_rows.push_back(std::move(rr));
      success_rows.push_back(std::move(sr));
    }
    if (reward_rows.empty()) continue;
    std::vector<std::string> header{"method"};
    header.insert(header.end(), ix.stresses().begin(), ix.stresses().end());
    section.tables.push_back(
        CellTable(env + ": reward", header, reward_rows, 2, 1.0, "mean nominal-episode reward"));
    section.tables.push_back(
        CellTable(env + ": success (%)", header, success_rows, 1, 100.0, "success rate (%)"));
  }
  if (section.tables.empty()) return;
  report->sections.push_back(std::move(section));
  report->csv.push_back(std::move(csv));
}

// runs, nominal episodes, run time, throughput and scalar feedback per method, in both byte
// conventions: this project's (8 per return broadcast on the team channel) and the published one
// (8 per rollout return, every rollout of every method)
void AddRuntime(const Index& ix, Report* report) {
  Section section{"Runtime and scalar feedback", {}, {}};
  Table md{"",
           "",
           {"env", "method", "runs", "episodes/run", "median runtime (s)", "median steps/s",
            "team-channel bytes/run", "published bytes/run"},
           {}};
  Table csv{"runtime",
            "",
            {"env", "method", "ablation", "runs", "episodes_mean", "runtime_median",
             "steps_per_second_median", "bytes_mean", "published_bytes_mean", "runtime_total"},
            {}};
  double total_seconds = 0.0;
  std::uint64_t total_steps = 0;
  std::vector<double> all_rates;
  for (const std::string& env : ix.envs()) {
    for (const std::string& method : ix.methods()) {
      for (const std::string& ablation : ix.ablations()) {
        std::vector<const RunRecord*> runs;
        for (const RunRecord& r : ix.runs()) {
          const RunSpec& s = r.spec;
          if (s.env == env && s.method == method && s.ablation == ablation) runs.push_back(&r);
        }
        if (runs.empty()) continue;
        std::vector<double> seconds, rates, bytes, published, episodes;
        for (const RunRecord* r : runs) {
          seconds.push_back(r->wall_seconds);
          rates.push_back(r->steps_per_second);
          bytes.push_back(static_cast<double>(r->scalar_feedback_bytes));
          published.push_back(static_cast<double>(r->published_feedback_bytes));
          episodes.push_back(static_cast<double>(r->episodes));
          total_seconds += r->wall_seconds;
          total_steps += r->steps_used;
        }
        all_rates.insert(all_rates.end(), rates.begin(), rates.end());
        const double ep = eval::ComputeMeanStd(episodes).mean;
        const double by = eval::ComputeMeanStd(bytes).mean;
        const double pub = eval::ComputeMeanStd(published).mean;
        const double runtime = *Median(seconds);
        const double rate = *Median(rates);
        md.rows.push_back({env, Variant(method, ablation), std::to_string(runs.size()),
                           Fixed(ep, 1), Fixed(runtime, 2), Fixed(rate, 0), Fixed(by, 0),
                           Fixed(pub, 0)});
        double sum = 0.0;
        for (const double s : seconds) sum += s;
        csv.rows.push_back({env, method, ablation, Num(runs.size()), Num(ep), Num(runtime),
                            Num(rate), Num(by), Num(pub), Num(sum)});
      }
    }
  }
  if (md.rows.empty()) return;
  std::string totals = std::to_string(ix.runs().size());
  totals.append(" runs, ")
      .append(std::to_string(total_steps))
      .append(" joint steps, ")
      .append(Fixed(total_seconds, 1))
      .append(" s of run time (the sum over runs; runs in parallel overlap), median ")
      .append(Fixed(*Median(all_rates), 0))
      .append(
          " steps/s per run. Pooled over levels and stress conditions. Team-channel bytes: 8 per "
          "scalar return broadcast on the team channel (0 for the methods that broadcast none). "
          "Published bytes: the published convention, 8 per rollout return for every rollout the "
          "run executed (nominal, baseline, candidate and gradient), for every method. Published "
          "reference: 285 steps/s and about 700 s per 200,000-step run (pure NumPy, one "
          "laptop-class machine).");
  section.paragraphs.push_back(std::move(totals));
  section.tables.push_back(std::move(md));
  report->sections.push_back(std::move(section));
  report->csv.push_back(std::move(csv));
}

// every run, in table order
void AddRunsCsv(const Index& ix, Report* report) {
  Table csv{
      "runs",
      "",
      {"env", "level", "method", "ablation", "stress", "seed", "budget", "steps_used", "episodes",
       "mean_reward", "success_rate", "mean_progress", "accepted_updates", "rollouts",
       "scalar_feedback_bytes", "published_feedback_bytes", "wall_seconds", "steps_per_second"},
      {}};
  const auto opt = [](const std::optional<double>& v) { return v ? Num(*v) : ""; };
  for (const std::string& env : ix.envs()) {
    for (const std::string& level : ix.levels()) {
      for (const std::string& method : ix.methods()) {
        for (const std::string& ablation : ix.ablations()) {
          for (const std::string& stress : ix.stresses()) {
            const Group* g = ix.Find(env, level, method, ablation, stress);
            if (g == nullptr) continue;
            for (const RunRecord* r : *g) {
              csv.rows.push_back({env, level, method, ablation, stress,
                                  std::to_string(r->spec.seed), std::to_string(r->budget),
                                  std::to_string(r->steps_used), std::to_string(r->episodes),
                                  opt(r->mean_reward), opt(r->success_rate), opt(r->mean_progress),
                                  std::to_string(r->accepted_updates), std::to_string(r->rollouts),
                                  std::to_string(r->scalar_feedback_bytes),
                                  std::to_string(r->published_feedback_bytes), Num(r->wall_seconds),
                                  Num(r->steps_per_second)});
            }
          }
        }
      }
    }
  }
  report->csv.push_back(std::move(csv));
}

}  // namespace dcada::sweep::internal
