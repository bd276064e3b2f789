#include "common/sweep/report.h"

#include <cmath>
#include <cstdio>

#include "common/sweep/internal/report_groups.h"

namespace dcada::sweep {
namespace {

void AppendRow(const std::vector<std::string>& cells, std::string* out) {
  out->append("|");
  for (const std::string& c : cells) out->append(" ").append(c).append(" |");
  out->append("\n");
}

std::string CsvCell(const std::string& c) {
  if (c.find_first_of(",\"\n") == std::string::npos) return c;
  std::string q = "\"";
  for (const char ch : c) {
    if (ch == '"') q.push_back('"');
    q.push_back(ch);
  }
  q.push_back('"');
  return q;
}

}  // namespace

std::string Fixed(double v, int decimals) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  std::string text = buf;
  // a negative value that rounds to zero prints without its sign
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) {
    text.erase(0, 1);
  }
  return text;
}

Report BuildReport(const std::vector<RunRecord>& runs, const ReportSettings& settings) {
  const internal::Index ix(runs);
  Report report;
  internal::AddPerLevel(ix, &report);
  internal::AddTargetLevel(ix, &report);
  internal::AddThresholds(ix, settings, &report);
  internal::AddContrasts(ix, settings, &report);
  internal::AddAblations(ix, settings, &report);
  internal::AddStress(ix, &report);
  internal::AddRuntime(ix, &report);
  internal::AddRunsCsv(ix, &report);
  return report;
}

std::string RenderMarkdown(const Report& report, const std::vector<std::string>& preamble,
                           const std::vector<std::pair<std::string, std::string>>& figures) {
  std::string md = "# dcada sweep report\n\n";
  for (const std::string& p : preamble) md.append(p).append("\n\n");
  for (const Section& s : report.sections) {
    md.append("## ").append(s.title).append("\n\n");
    for (const std::string& p : s.paragraphs) md.append(p).append("\n\n");
    for (const Table& t : s.tables) {
      if (!t.name.empty()) md.append("### ").append(t.name).append("\n\n");
      if (!t.caption.empty()) md.append(t.caption).append("\n\n");
      AppendRow(t.header, &md);
      AppendRow(std::vector<std::string>(t.header.size(), "---"), &md);
      for (const auto& row : t.rows) AppendRow(row, &md);
      md.append("\n");
    }
  }
  if (!figures.empty()) {
    md.append("## Figures\n\n");
    for (const auto& [file, caption] : figures) {
      md.append("![").append(caption).append("](").append(file).append(")\n\n");
    }
  }
  return md;
}

std::string RenderCsv(const Table& table) {
  std::string out;
  const auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) out.push_back(',');
      out.append(CsvCell(cells[i]));
    }
    out.push_back('\n');
  };
  line(table.header);
  for (const auto& row : table.rows) line(row);
  return out;
}

}  // namespace dcada::sweep
