#include "cmpcc/report/report_writer.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "cmpcc/io/load_error.hpp"
#include "cmpcc/report/html_escape.hpp"

namespace cmpcc::report {

using nlohmann::json;

namespace {

std::string joinPath(const std::string& dir, const std::string& name) {
  if (dir.empty()) return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

template <class Json>
Json readJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::LoadError(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return Json::parse(text.str());
  } catch (const nlohmann::json::parse_error& error) {
    // nlohmann reports a byte offset; a line number is what an editor can jump to.
    const std::string content = text.str();
    const std::size_t offset =
        std::min(content.size(), static_cast<std::size_t>(error.byte > 0 ? error.byte - 1 : 0));
    const long line =
        1 + static_cast<long>(std::count(content.begin(), content.begin() + offset, '\n'));
    throw io::LoadError(path, "line " + std::to_string(line), "invalid JSON");
  }
}

// Writes every "</tag" (any letter case; `closing` is lower-case, e.g. "</script") as "<\/tag",
// keeping the original letters.
std::string escapeClosingTag(const std::string& text, const std::string& closing) {
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    bool match = i + closing.size() <= text.size();
    for (std::size_t k = 0; match && k < closing.size(); ++k) {
      match = std::tolower(static_cast<unsigned char>(text[i + k])) == closing[k];
    }
    if (match) {
      out += "<\\/";
      out.append(text, i + 2, closing.size() - 2);
      i += closing.size();
    } else {
      out += text[i++];
    }
  }
  return out;
}

// JSON inside <script type="application/json">: '<', '>' and '&' occur only inside strings in
// compact JSON, where their \u escapes mean the same; without them no "</script" or "<!--" is left.
template <class Json>
std::string scriptSafeJson(const Json& value) {
  const std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);
  std::string out;
  out.reserve(text.size() + 64);
  for (const char ch : text) {
    if (ch == '<')
      out += "\\u003c";
    else if (ch == '>')
      out += "\\u003e";
    else if (ch == '&')
      out += "\\u0026";
    else
      out += ch;
  }
  return out;
}

std::string runName(const std::string& run_dir) {
  std::string dir = run_dir;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  const std::size_t slash = dir.find_last_of('/');
  return slash == std::string::npos ? dir : dir.substr(slash + 1);
}

}  // namespace

std::string renderReportHtml(const nlohmann::ordered_json& summary, const json& data,
                             const std::string& run_name, const Bundle& bundle) {
  if (bundle.script.empty()) throw std::invalid_argument("report bundle: the script is empty");
  // "<\/script" means the same in every JavaScript context where "</script" can legally occur
  // (strings, templates, regular expressions, comments); likewise "<\/style" in CSS strings.
  const std::string script = escapeClosingTag(bundle.script, "</script");
  const std::string style = escapeClosingTag(bundle.style, "</style");
  if (script.find("<!--") != std::string::npos) {
    throw std::invalid_argument(
        "report bundle: the script contains '<!--', which HTML script parsing treats specially");
  }
  const json source = {{"run_dir", run_name}, {"generator", "cmpcc report"}};
  const std::string title =
      data.contains("title") ? data["title"].get<std::string>() : "cmpcc flight report";

  std::string html;
  html.reserve(script.size() + style.size() + 1024);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<meta name=\"generator\" content=\"cmpcc report\">\n";
  html += "<title>" + escapeHtml(title) + "</title>\n";
  html += "<style>\n" + style + "\n</style>\n</head>\n<body>\n<div id=\"app\"></div>\n";
  html += "<script type=\"application/json\" id=\"cmpcc-report-data\">";
  html += "{\"summary\":" + scriptSafeJson(summary) + ",\"data\":" + scriptSafeJson(data) +
          ",\"source\":" + scriptSafeJson(source) + "}";
  html += "</script>\n<script>\n" + script + "\n</script>\n</body>\n</html>\n";
  return html;
}

std::string writeReport(const std::string& run_dir, const Bundle& bundle,
                        const ReportLimits& limits) {
  limits.validate();
  const std::string summary_path = joinPath(run_dir, "summary.json");
  const std::string data_path = joinPath(run_dir, "report_data.json");
  const json summary = readJson<json>(summary_path);
  validateSummary(summary, summary_path);
  const json data = readJson<json>(data_path);
  validateReportData(data, data_path);
  for (const auto& [name, controller] : data["controllers"].items()) {
    if (!summary.contains(name)) {
      throw io::LoadError(summary_path, name,
                          "missing: report_data.json has controller '" + name + "'");
    }
  }
  for (const auto& [name, metrics] : summary.items()) {
    if (!data["controllers"].contains(name)) {
      throw io::LoadError(data_path, "controllers." + name,
                          "missing: summary.json has controller '" + name + "'");
    }
  }
  const std::string html =
      // The table lists the metrics in summary.json's order, so it is inlined as read.
      renderReportHtml(readJson<nlohmann::ordered_json>(summary_path),
                       shrinkReportData(data, limits), runName(run_dir), bundle);

  const std::string path = joinPath(run_dir, "report.html");
  const std::string temp = joinPath(run_dir, ".report.html.tmp." + std::to_string(::getpid()));
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(temp + ": cannot create: " + std::strerror(errno));
    out.write(html.data(), static_cast<std::streamsize>(html.size()));
    out.close();
    if (!out) {
      std::remove(temp.c_str());
      throw std::runtime_error(temp + ": write failed");
    }
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temp.c_str());
    throw std::runtime_error(path + ": cannot rename " + temp + " to it: " + reason);
  }
  return path;
}

std::string writeReport(const std::string& run_dir) {
  return writeReport(run_dir, embeddedBundle());
}

}  // namespace cmpcc::report
