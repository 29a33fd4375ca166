#include "bench/eval/html_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "bench/eval/json.h"
#include "core/csv.h"
#include "core/error.h"

namespace adt::eval {
namespace {

namespace fs = std::filesystem;

// Table sorting (click a header; numbers compare as numbers) and filtering (the box above a
// key/value table), inline so the page needs no network.
constexpr std::string_view kScript = R"JS(
function adtSort(th) {
  const table = th.closest('table');
  const body = table.tBodies[0];
  const col = Array.prototype.indexOf.call(th.parentNode.children, th);
  const asc = th.dataset.dir !== 'asc';
  for (const h of th.parentNode.children) delete h.dataset.dir;
  th.dataset.dir = asc ? 'asc' : 'desc';
  const key = (row) => row.children[col] ? row.children[col].textContent.trim() : '';
  const rows = Array.from(body.rows);
  rows.sort((a, b) => {
    const x = key(a), y = key(b);
    const nx = parseFloat(x), ny = parseFloat(y);
    const c = (!isNaN(nx) && !isNaN(ny)) ? nx - ny : x.localeCompare(y);
    return asc ? c : -c;
  });
  for (const r of rows) body.appendChild(r);
}
function adtFilter(input) {
  const body = document.getElementById(input.dataset.table).tBodies[0];
  const q = input.value.toLowerCase();
  for (const r of body.rows) r.style.display = r.textContent.toLowerCase().includes(q) ? '' : 'none';
}
document.addEventListener('DOMContentLoaded', () => {
  for (const th of document.querySelectorAll('table.sortable th')) {
    th.addEventListener('click', () => adtSort(th));
  }
  for (const input of document.querySelectorAll('input.filter')) {
    input.addEventListener('input', () => adtFilter(input));
  }
});
)JS";

constexpr std::string_view kStyle = R"CSS(
body { font-family: DejaVu Sans, Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1300px;
       color: #222; line-height: 1.4; padding: 0 1em; }
h1 { border-bottom: 2px solid #345; padding-bottom: .2em; }
h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: .8em 0; font-size: 90%; }
th, td { border: 1px solid #ccc; padding: .25em .6em; text-align: right; }
th { background: #eef2f6; cursor: pointer; user-select: none; }
th[data-dir=asc]::after { content: ' \25B2'; } th[data-dir=desc]::after { content: ' \25BC'; }
td:first-child, th:first-child { text-align: left; }
tr.fail td { background: #fde2e2; } tr.error td { background: #fff1cc; }
pre { background: #f6f8fa; padding: .8em; overflow: auto; font-size: 85%; }
code { background: #f0f0f0; padding: 0 .2em; }
figure { margin: 1.2em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 85%; color: #555; }
.note { background: #fff8e1; border-left: 4px solid #e0a800; padding: .4em .8em; }
input.filter { margin: .4em 0; padding: .2em .4em; width: 24em; }
)CSS";

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::string Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

// Inline Markdown: `code`, **bold**; the rest escaped.
std::string Inline(std::string_view text) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == '`') {
      const auto end = text.find('`', i + 1);
      if (end != std::string_view::npos) {
        out += "<code>" + EscapeHtml(text.substr(i + 1, end - i - 1)) + "</code>";
        i = end + 1;
        continue;
      }
    }
    if (text.substr(i, 2) == "**") {
      const auto end = text.find("**", i + 2);
      if (end != std::string_view::npos) {
        out += "<strong>" + EscapeHtml(text.substr(i + 2, end - i - 2)) + "</strong>";
        i = end + 2;
        continue;
      }
    }
    out += EscapeHtml(text.substr(i, 1));
    ++i;
  }
  return out;
}

std::vector<std::string> SplitRow(std::string_view line) {
  std::string s = Trim(line);
  if (!s.empty() && s.front() == '|') s.erase(0, 1);
  if (!s.empty() && s.back() == '|') s.pop_back();
  std::vector<std::string> cells;
  std::string cell;
  for (char c : s) {
    if (c == '|') {
      cells.push_back(Trim(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(Trim(cell));
  return cells;
}

bool IsSeparatorRow(std::string_view line) {
  const std::string s = Trim(line);
  if (s.empty() || s.front() != '|') return false;
  return s.find_first_not_of("|-: ") == std::string::npos && s.find('-') != std::string::npos;
}

class TableBuilder {
 public:
  explicit TableBuilder(std::size_t max_rows) : max_rows_(max_rows) {}
  // total_rows: the rows the source has (more than `rows` when its reader kept only the first
  // max_rows(); 0 means rows.size()).
  std::string Build(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                    const std::string& id = {}, const std::vector<std::string>& row_classes = {},
                    std::size_t total_rows = 0) {
    total_rows = std::max(total_rows, rows.size());
    std::ostringstream os;
    os << "<table class=\"sortable\"" << (id.empty() ? "" : " id=\"" + id + "\"") << "><thead><tr>";
    for (const auto& h : header) os << "<th>" << Inline(h) << "</th>";
    os << "</tr></thead><tbody>\n";
    const std::size_t n = std::min(rows.size(), max_rows_);
    for (std::size_t r = 0; r < n; ++r) {
      os << "<tr" << (r < row_classes.size() && !row_classes[r].empty() ? " class=\"" + row_classes[r] + "\"" : "")
         << ">";
      for (const auto& c : rows[r]) os << "<td>" << Inline(c) << "</td>";
      os << "</tr>\n";
    }
    os << "</tbody></table>\n";
    if (total_rows > n) {
      os << "<p class=\"note\">" << total_rows - n << " more rows are in the file (the page keeps "
         << max_rows_ << ").</p>\n";
    }
    ++count_;
    return os.str();
  }
  std::size_t count() const { return count_; }
  std::size_t max_rows() const { return max_rows_; }

 private:
  std::size_t max_rows_;
  std::size_t count_ = 0;
};

// Lines of a Markdown text, one at a time with one line of look-ahead: a summary.md of a million
// runs is converted without holding it (a table keeps only the rows the page shows).
class MarkdownLines {
 public:
  explicit MarkdownLines(std::istream* in) : in_(in) { have_next_ = static_cast<bool>(std::getline(*in_, next_)); }
  bool Next(std::string* line) {
    if (!have_next_) return false;
    line->swap(next_);
    have_next_ = static_cast<bool>(std::getline(*in_, next_));
    return true;
  }
  const std::string* Peek() const { return have_next_ ? &next_ : nullptr; }

 private:
  std::istream* in_;
  std::string next_;
  bool have_next_ = false;
};

std::string MarkdownToHtmlImpl(std::istream* markdown, TableBuilder* tables) {
  MarkdownLines lines(markdown);
  std::ostringstream out;
  std::string paragraph;
  auto flush_paragraph = [&] {
    if (!paragraph.empty()) out << "<p>" << Inline(paragraph) << "</p>\n";
    paragraph.clear();
  };
  std::string raw;
  while (lines.Next(&raw)) {
    const std::string line = Trim(raw);
    if (line.rfind("```", 0) == 0) {
      flush_paragraph();
      out << "<pre>";
      while (lines.Next(&raw) && Trim(raw).rfind("```", 0) != 0) out << EscapeHtml(raw) << "\n";
      out << "</pre>\n";
      continue;
    }
    if (line.empty()) {
      flush_paragraph();
      continue;
    }
    if (line.front() == '#') {
      flush_paragraph();
      std::size_t level = line.find_first_not_of('#');
      if (level != std::string::npos && level <= 6 && line[level] == ' ') {
        // The page's own title is the only <h1>.
        const std::size_t h = std::min<std::size_t>(level + 1, 6);
        out << "<h" << h << ">" << Inline(Trim(line.substr(level))) << "</h" << h << ">\n";
        continue;
      }
    }
    if (line.front() == '|' && lines.Peek() != nullptr && IsSeparatorRow(*lines.Peek())) {
      flush_paragraph();
      const std::vector<std::string> header = SplitRow(line);
      lines.Next(&raw);  // the separator
      std::vector<std::vector<std::string>> rows;
      std::size_t total = 0;
      while (lines.Peek() != nullptr && Trim(*lines.Peek()).rfind('|', 0) == 0) {
        lines.Next(&raw);
        if (++total <= tables->max_rows()) rows.push_back(SplitRow(raw));
      }
      out << tables->Build(header, rows, {}, {}, total);
      continue;
    }
    if (line.rfind("- ", 0) == 0 || line.rfind("* ", 0) == 0) {
      flush_paragraph();
      out << "<ul>\n" << "<li>" << Inline(line.substr(2)) << "</li>\n";
      while (lines.Peek() != nullptr) {
        const std::string item = Trim(*lines.Peek());
        if (item.rfind("- ", 0) != 0 && item.rfind("* ", 0) != 0) break;
        lines.Next(&raw);
        out << "<li>" << Inline(item.substr(2)) << "</li>\n";
      }
      out << "</ul>\n";
      continue;
    }
    if (!paragraph.empty()) paragraph += ' ';
    paragraph += line;
  }
  flush_paragraph();
  return out.str();
}

// The header and the first max_rows records of a CSV file, and how many records it has, read a
// line at a time (a record with a quoted line break spans lines: it ends where its quotes balance).
struct CsvHead {
  CsvTable table;
  std::size_t total_rows = 0;
};
CsvHead ReadCsvHead(const std::string& path, std::size_t max_rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::string head, line, record;
  bool have_header = false;
  std::size_t records = 0;
  bool open_quote = false;
  std::size_t line_number = 0, record_line = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!open_quote && record.empty()) record_line = line_number;
    if (!open_quote && (Trim(line).empty() || line.front() == '#')) {
      if (records <= max_rows) head += line + "\n";  // keeps Parse's line numbers
      continue;
    }
    record += line;
    record += '\n';
    open_quote ^= (std::count(line.begin(), line.end(), '"') % 2) != 0;
    if (open_quote) continue;
    if (!have_header) {
      have_header = true;
    } else {
      ++records;
    }
    if (records <= max_rows) head += record;
    record.clear();
  }
  if (in.bad()) throw InputError(path + ": read error");
  // A truncated file (a quote never closed) is an error at the record's own line, wherever it is.
  if (open_quote) throw InputError(path + ":" + std::to_string(record_line) + ": unclosed quote");
  CsvHead h{CsvTable::Parse(head, path), records};
  return h;
}

std::string FormatNumber(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}

void Flatten(const nlohmann::json& j, const std::string& prefix, std::vector<std::vector<std::string>>* rows) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) Flatten(*it, prefix.empty() ? it.key() : prefix + "." + it.key(), rows);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) Flatten(j[i], prefix + "[" + std::to_string(i) + "]", rows);
  } else if (j.is_number()) {
    rows->push_back({prefix, FormatNumber(j.get<double>())});
  } else if (j.is_string()) {
    rows->push_back({prefix, j.get<std::string>()});
  } else if (j.is_boolean()) {
    rows->push_back({prefix, j.get<bool>() ? "true" : "false"});
  } else {
    rows->push_back({prefix, "n/a"});
  }
}

nlohmann::json ParseJsonFile(const fs::path& path) { return ReadJsonFile(path.string()); }

std::string XmlUnescape(std::string s) {
  static const std::pair<std::string_view, std::string_view> kEntities[] = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}};
  for (const auto& [from, to] : kEntities) {
    for (std::size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) {
      s.replace(pos, from.size(), to);
    }
  }
  return s;
}

std::string XmlAttribute(std::string_view tag, std::string_view name) {
  const std::string key = " " + std::string(name) + "=\"";
  const auto b = tag.find(key);
  if (b == std::string_view::npos) return {};
  const auto e = tag.find('"', b + key.size());
  if (e == std::string_view::npos) return {};
  return XmlUnescape(std::string(tag.substr(b + key.size(), e - b - key.size())));
}

// The <testcase> elements of a JUnit file the bench wrote: name, class, time, verdict, message.
void JunitRows(const std::string& xml, std::vector<std::vector<std::string>>* rows, std::vector<std::string>* classes) {
  for (std::size_t pos = 0; (pos = xml.find("<testcase", pos)) != std::string::npos;) {
    const auto tag_end = xml.find('>', pos);
    if (tag_end == std::string::npos) break;
    const std::string_view tag(xml.data() + pos, tag_end - pos);
    const bool self_closed = tag_end > 0 && xml[tag_end - 1] == '/';
    std::string body;
    std::size_t next = tag_end + 1;
    if (!self_closed) {
      const auto close = xml.find("</testcase>", tag_end);
      body = xml.substr(tag_end + 1, close == std::string::npos ? std::string::npos : close - tag_end - 1);
      next = close == std::string::npos ? xml.size() : close;
    }
    std::string verdict = "pass", message, cls;
    for (std::string_view kind : {"failure", "error", "skipped"}) {
      std::string open_tag = "<";
      open_tag += kind;
      const auto at = body.find(open_tag);
      if (at == std::string::npos) continue;
      verdict = kind == "failure" ? "fail" : std::string(kind);
      cls = kind == "skipped" ? "" : verdict;
      message = XmlAttribute(std::string_view(body).substr(at, body.find('>', at) - at), "message");
      break;
    }
    rows->push_back({XmlAttribute(tag, "classname"), XmlAttribute(tag, "name"), verdict, XmlAttribute(tag, "time"),
                     message});
    classes->push_back(cls);
    pos = next;
  }
}

std::string TitleOf(const fs::path& dir) {
  if (IsFile(dir / "run.json")) {
    try {
      const nlohmann::json run = ParseJsonFile(dir / "run.json");
      if (run.contains("scenario") && run["scenario"].is_string()) return "Run " + run["scenario"].get<std::string>();
    } catch (const InputError&) {
    }
  }
  for (const char* manifest : {"sweep_manifest.yaml", "../sweep_manifest.yaml"}) {
    if (!IsFile(dir / manifest)) continue;
    std::istringstream is(ReadTextFile((dir / manifest).string()));
    for (std::string line; std::getline(is, line);) {
      if (line.rfind("name:", 0) == 0) return "Sweep " + Trim(line.substr(5));
    }
  }
  return fs::absolute(dir).lexically_normal().filename().string();
}

// PNG figures of the directory and of its plots/ and figures/ folders, sorted by path.
std::vector<fs::path> Figures(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const char* sub : {"", "plots", "figures"}) {
    std::error_code ec;
    const fs::path d = dir / sub;
    if (!fs::is_directory(d, ec)) continue;
    for (const auto& entry : fs::directory_iterator(d, ec)) {
      if (entry.is_regular_file() && entry.path().extension() == ".png") out.push_back(entry.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

bool HtmlReportOptions::IsValid(std::string* why) const {
  if (max_table_rows == 0) {
    if (why) *why = "max_table_rows must be > 0";
    return false;
  }
  return true;
}

std::string HtmlReportSummary::BriefReport() const {
  return "report: " + path + " (" + std::to_string(tables) + " tables, " + std::to_string(figures) + " figures, " +
         std::to_string((bytes + 1023) / 1024) + " KiB)";
}

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto n = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                   static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += kAlphabet[n & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const auto n = (static_cast<unsigned char>(bytes[i]) << 16) | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += two ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string MarkdownToHtml(std::string_view markdown) {
  TableBuilder tables(static_cast<std::size_t>(-1));
  std::istringstream in{std::string(markdown)};
  return MarkdownToHtmlImpl(&in, &tables);
}

HtmlReportSummary WriteHtmlReport(const std::string& dir_text, const HtmlReportOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("html report: " + why);
  const fs::path dir(dir_text);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("'" + dir_text + "' is not a directory");
  static const char* kKnown[] = {"run.json", "summary.md", "report.md", "metrics.json", "summary.csv", "junit.xml"};
  if (std::none_of(std::begin(kKnown), std::end(kKnown), [&](const char* f) { return IsFile(dir / f); })) {
    throw InputError("'" + dir_text +
                     "' holds no bench results (none of run.json, summary.md, report.md, metrics.json, "
                     "summary.csv, junit.xml)");
  }

  TableBuilder tables(options.max_table_rows);
  HtmlReportSummary summary;
  summary.path = (dir / "report.html").string();
  const std::string title = options.title.empty() ? TitleOf(dir) : options.title;
  std::ostringstream body;
  std::ostringstream toc;
  auto section = [&](const std::string& id, const std::string& heading) {
    body << "<h2 id=\"" << id << "\">" << EscapeHtml(heading) << "</h2>\n";
    toc << "<li><a href=\"#" << id << "\">" << EscapeHtml(heading) << "</a></li>";
  };

  const bool has_run_marker = IsFile(dir / "run.json");
  if (IsFile(dir / "summary.md") && !IsFile(dir / "summary.csv") && !has_run_marker && !options.run_finishing) {
    body << "<p class=\"note\">This run directory has no run.json: the run did not finish, and its files may be "
            "partial.</p>\n";
  }
  for (const char* md : {"summary.md", "report.md"}) {
    if (!IsFile(dir / md)) continue;
    section(std::string(md) == "summary.md" ? "summary" : "report", std::string(md) == "summary.md" ? "Summary" : "Report");
    std::ifstream in(dir / md, std::ios::binary);
    if (!in) throw InputError((dir / md).string() + ": cannot open");
    body << MarkdownToHtmlImpl(&in, &tables);
    if (in.bad()) throw InputError((dir / md).string() + ": read error");
  }
  if (IsFile(dir / "junit.xml")) {
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> classes;
    JunitRows(ReadTextFile((dir / "junit.xml").string()), &rows, &classes);
    const auto failed = std::count_if(rows.begin(), rows.end(), [](const auto& r) { return r[2] != "pass" && r[2] != "skipped"; });
    section("verdicts", "Verdicts");
    body << "<p>" << rows.size() << " criteria, " << failed << " not passed.</p>\n";
    body << tables.Build({"case", "criterion", "verdict", "time (s)", "message"}, rows, "verdicts", classes);
  }
  if (IsFile(dir / "summary.csv")) {
    const CsvHead head = ReadCsvHead((dir / "summary.csv").string(), tables.max_rows());
    const CsvTable& csv = head.table;
    std::vector<std::vector<std::string>> rows(csv.rows());
    for (std::size_t r = 0; r < csv.rows(); ++r) {
      for (std::size_t c = 0; c < csv.header().size(); ++c) rows[r].push_back(csv.Text(r, c));
    }
    section("runs", "Runs");
    body << tables.Build(csv.header(), rows, "runs", {}, head.total_rows);
  }
  for (const char* json : {"metrics.json", "faults.json"}) {
    if (!IsFile(dir / json)) continue;
    std::vector<std::vector<std::string>> rows;
    Flatten(ParseJsonFile(dir / json), "", &rows);
    const std::string id = std::string(json) == "metrics.json" ? "metrics" : "faults";
    section(id, std::string(json) == "metrics.json" ? "Every metric" : "Fault metrics");
    body << "<input class=\"filter\" type=\"search\" placeholder=\"filter rows\" data-table=\"" << id << "-table\">\n";
    body << tables.Build({"key", "value"}, rows, id + "-table");
  }
  const std::vector<fs::path> figures = Figures(dir);
  if (!figures.empty()) {
    section("figures", "Figures");
    for (const fs::path& f : figures) {
      const std::string rel = f.lexically_relative(dir).string();
      std::error_code size_ec;
      const auto size = fs::file_size(f, size_ec);
      body << "<figure>";
      if (!size_ec && size <= options.max_inline_image_bytes) {
        body << "<img alt=\"" << EscapeHtml(rel) << "\" src=\"data:image/png;base64," << Base64(ReadTextFile(f.string()))
             << "\">";
      } else {
        body << "<a href=\"" << EscapeHtml(rel) << "\">" << EscapeHtml(rel) << "</a> (too large to inline)";
      }
      body << "<figcaption>" << EscapeHtml(rel) << "</figcaption></figure>\n";
      ++summary.figures;
    }
  }
  bool inputs = false;
  for (const char* text : {"resolved_scenario.yaml", "sweep_manifest.yaml", "run.json"}) {
    if (!IsFile(dir / text)) continue;
    if (!inputs) section("inputs", "Inputs");
    inputs = true;
    body << "<details><summary>" << text << "</summary><pre>" << EscapeHtml(ReadTextFile((dir / text).string()))
         << "</pre></details>\n";
  }

  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << EscapeHtml(title)
       << "</title>\n<style>" << kStyle << "</style>\n<script>" << kScript << "</script>\n</head><body>\n<h1>"
       << EscapeHtml(title) << "</h1>\n<nav><ul>" << toc.str() << "</ul></nav>\n"
       << body.str() << "<p class=\"foot\">Written by adtbench from the files of this directory.</p>\n</body></html>\n";
  const std::string html = page.str();
  WriteFileAtomic(summary.path, html);
  summary.tables = tables.count();
  summary.bytes = html.size();
  return summary;
}

}  // namespace adt::eval
