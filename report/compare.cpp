#include "report/compare.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <toml++/toml.h>
#include <kainjow/mustache.hpp>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "core/number_text.h"
#include "core/replaced_directory.h"
#include "core/task_pool.h"
#include "core/version.h"
#include "render/error.h"
#include "render/image.h"
#include "report/detail/report_reader.h"

namespace washboard::report {

namespace templates {
extern const char* const compare_html;
}

using core::make_staging_directory;
using core::OutputError;
using core::program_version;
using core::replace_directory;
using core::write_files_atomic;
using detail::ReportReader;
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kTool = "washboard compare";

struct Report {
  std::string label;   // "baseline" or "new"
  ReportReader files;  // the report's directory: where summary.json, figures/ and data/ are
  json summary;
};

Report load_report(const std::string& path, const std::string& label) {
  std::error_code ec;
  fs::path summary = path;
  if (fs::is_directory(summary, ec)) summary /= "summary.json";
  if (!fs::exists(summary, ec))
    throw CompareInputError(summary.string() + ": no summary.json (" + label +
                            " must be a report directory or its summary.json)");
  const std::string text = detail::read_named_file(summary, detail::kReportJsonLimitBytes);
  fs::path dir = summary.parent_path();
  return {label, ReportReader(dir.empty() ? fs::path(".") : dir),
          detail::parse_summary_json(text, summary.string())};
}

// Inputs a report should have and does not, or that cannot be read: they make the verdict
// "bad input" (exit 2), and the page says which.
struct Problems {
  std::vector<std::string> lines;
  void add(const std::string& line) { lines.push_back(line); }
};

// A data file of one report: its text, or nullopt with the reason in `problems` (missing is
// a problem only when `required`).
std::optional<std::string> data_file(const Report& r, const std::string& name, bool required,
                                     Problems& problems) {
  try {
    std::optional<std::string> text = r.files.read("data/" + name, detail::kReportDataLimitBytes);
    if (!text && required) problems.add(r.label + " data/" + name + " is missing");
    return text;
  } catch (const CompareInputError& e) {
    problems.add(r.label + " " + e.what());
    return std::nullopt;
  }
}

// ---- configuration and versions --------------------------------------------------------

void flatten(const toml::node& node, const std::string& key,
             std::map<std::string, std::string>& out) {
  if (const toml::table* t = node.as_table()) {
    for (const auto& [k, v] : *t)
      flatten(v, key.empty() ? std::string(k.str()) : key + "." + std::string(k.str()), out);
    return;
  }
  if (const toml::array* a = node.as_array(); a && a->is_array_of_tables()) {
    // [[case]] entries by name, so that a reordered list is no difference.
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::table& t = *a->get(i)->as_table();
      const auto name = t["name"].value<std::string>();
      flatten(t, key + "." + (name ? *name : std::to_string(i)), out);
    }
    return;
  }
  std::ostringstream s;
  node.visit([&](const auto& n) { s << n; });
  out[key] = s.str();
}

std::map<std::string, std::string> config_keys(const Report& r, bool& found, Problems& problems) {
  std::map<std::string, std::string> out;
  const std::optional<std::string> text = data_file(r, "config.toml", true, problems);
  found = text.has_value();
  if (!found) return out;
  const std::string name = (r.files.root() / "data" / "config.toml").string();
  try {
    flatten(toml::parse(*text, name), "", out);
  } catch (const toml::parse_error& e) {
    problems.add(r.label + " " + name + ": malformed TOML (" + std::string(e.description()) + ")");
    found = false;
  }
  return out;
}

json value_or_null(const json& j, const std::string& key) {
  return j.is_object() && j.contains(key) ? j[key] : json();
}

std::string text_of(const json& j) {
  if (j.is_null()) return "(absent)";
  if (j.is_string()) return j.get<std::string>();
  return j.dump();
}

json compare_config(const Report& a, const Report& b, Problems& problems) {
  json out;
  const json sa = value_or_null(a.summary, "config_sha256"),
             sb = value_or_null(b.summary, "config_sha256");
  out["baseline_sha256"] = sa;
  out["new_sha256"] = sb;
  json diffs = json::array();
  bool found_a = false, found_b = false;
  const auto ka = config_keys(a, found_a, problems), kb = config_keys(b, found_b, problems);
  if (found_a && found_b) {
    std::map<std::string, int> keys;
    for (const auto& [k, v] : ka) keys[k];
    for (const auto& [k, v] : kb) keys[k];
    for (const auto& [k, unused] : keys) {
      const auto ia = ka.find(k), ib = kb.find(k);
      const json va = ia == ka.end() ? json() : json(ia->second);
      const json vb = ib == kb.end() ? json() : json(ib->second);
      if (va != vb) diffs.push_back({{"key", k}, {"baseline", va}, {"new", vb}});
    }
  } else if (sa != sb) {
    diffs.push_back({{"key", "config_sha256"}, {"baseline", sa}, {"new", sb}});
  }
  out["differences"] = diffs;
  // Not read is not the same: without both files only the checksums were compared.
  out["compared_keys"] = found_a && found_b;
  out["same"] = diffs.empty() && sa == sb && found_a && found_b;
  return out;
}

json compare_versions(const Report& a, const Report& b) {
  json diffs = json::array();
  json va = value_or_null(a.summary, "versions"), vb = value_or_null(b.summary, "versions");
  va["built_utc"] = value_or_null(a.summary, "built_utc");
  vb["built_utc"] = value_or_null(b.summary, "built_utc");
  std::map<std::string, int> keys;
  for (const auto& [k, v] : va.items()) keys[k];
  for (const auto& [k, v] : vb.items()) keys[k];
  for (const auto& [k, unused] : keys) {
    const json x = value_or_null(va, k), y = value_or_null(vb, k);
    if (x != y) diffs.push_back({{"key", k}, {"baseline", x}, {"new", y}});
  }
  return diffs;
}

// ---- figures ---------------------------------------------------------------------------

struct FigureJob {
  std::string file;  // as summary.json names it, e.g. figures/fig03_consolidation.png
  std::string stem;  // the name its images get in the page's figures/: safe and unique
  bool in_a = false, in_b = false;
  json result;
};

// A figure's name in the compare page's figures/: the file's stem with anything but
// letters, digits, '.', '-' and '_' replaced, made unique (two reports may name
// figures/a.png and other/a.png, or a crafted one "../../a.png").
std::string safe_stem(const std::string& file, std::map<std::string, int>& taken) {
  std::string stem = fs::path(file).stem().string();
  for (char& ch : stem)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-' && ch != '_')
      ch = '_';
  if (stem.empty() || stem[0] == '.') stem = "figure" + stem;
  const int n = taken[stem]++;
  return n == 0 ? stem : stem + "-" + std::to_string(n + 1);
}

// One report's figure: its bytes and pixels, or the reason it cannot be compared.
struct ReadFigure {
  std::optional<std::string> bytes;
  render::Image image;
  std::string error;
};

ReadFigure read_figure(const Report& r, const std::string& file) {
  ReadFigure f;
  try {
    f.bytes = r.files.read(file, detail::kFigureLimitBytes);
    if (!f.bytes) {
      f.error = r.label + ": " + (r.files.root() / file).string() + ": no such file";
      return f;
    }
    core::throw_if_interrupted();
    f.image =
        render::decode_png(*f.bytes, (r.files.root() / file).string(), detail::kFigureLimitPixels);
  } catch (const CompareInputError& e) {
    f.error = r.label + ": " + e.what();
  } catch (const render::RenderError& e) {
    f.error = r.label + ": " + e.what();
  }
  core::throw_if_interrupted();
  return f;
}

void compare_figure(const Report& a, const Report& b, const CompareOptions& o,
                    const fs::path& staging, FigureJob& job) {
  json& r = job.result;
  r["file"] = job.file;
  if (!job.in_a || !job.in_b) {
    // Read all the same: a figure only one report names must be a file of that report.
    const ReadFigure f = read_figure(job.in_a ? a : b, job.file);
    r["status"] = f.error.empty() ? (job.in_a ? "removed" : "added") : "error";
    if (!f.error.empty()) r["error"] = f.error;
    r["exceeds"] = true;
    return;
  }
  const fs::path out = staging / "figures";
  auto keep = [&](const ReadFigure& f, const std::string& suffix) {
    if (!f.bytes) return json();
    core::write_file_atomic((out / (job.stem + suffix)).string(), *f.bytes);
    return json("figures/" + job.stem + suffix);
  };
  core::throw_if_interrupted();
  const ReadFigure fa = read_figure(a, job.file);
  const ReadFigure fb = read_figure(b, job.file);
  std::string error = fa.error;
  if (!fb.error.empty()) error += (error.empty() ? "" : "; ") + fb.error;
  const render::Image &ia = fa.image, &ib = fb.image;
  if (error.empty() && (ia.width != ib.width || ia.height != ib.height))
    error = "images of different sizes: baseline " + std::to_string(ia.width) + "x" +
            std::to_string(ia.height) + ", new " + std::to_string(ib.width) + "x" +
            std::to_string(ib.height);
  if (!error.empty()) {
    r["status"] = "error";
    r["error"] = error;
    r["exceeds"] = true;
    // Only images that decoded are put on the page (a crafted file is not republished).
    r["baseline_image"] = fa.error.empty() ? keep(fa, ".baseline.png") : json();
    r["new_image"] = fb.error.empty() ? keep(fb, ".new.png") : json();
    return;
  }
  r["width"] = ia.width;
  r["height"] = ia.height;
  r["baseline_sha256"] = ia.pixel_sha256();
  r["new_sha256"] = ib.pixel_sha256();
  if (r["baseline_sha256"] == r["new_sha256"]) {
    r["status"] = "same";
    r["rms"] = 0.0;
    r["max_channel_difference"] = 0;
    r["differing_pixels"] = 0;
    r["exceeds"] = false;
    return;
  }
  const render::PixelDifference d = render::pixel_difference(ia, ib);
  r["status"] = "changed";
  r["rms"] = d.rms;
  r["max_channel_difference"] = d.max_channel_difference;
  r["differing_pixels"] = d.differing_pixels;
  r["exceeds"] = d.rms > o.figure_rms;
  r["baseline_image"] = keep(fa, ".baseline.png");
  r["new_image"] = keep(fb, ".new.png");
  core::throw_if_interrupted();
  render::difference_image(ia, ib).write_png((out / (job.stem + ".diff.png")).string(),
                                             "washboard compare: difference " + job.stem);
  r["diff_image"] = "figures/" + job.stem + ".diff.png";
}

json compare_figures(const Report& a, const Report& b, const CompareOptions& o,
                     const fs::path& staging) {
  std::vector<FigureJob> jobs;
  std::map<std::string, std::size_t> index;
  std::map<std::string, int> stems;
  for (const Report* r : {&a, &b})
    for (const json& f : r->summary["figures"]) {
      const std::string file = f["file"];
      auto [it, fresh] = index.emplace(file, jobs.size());
      if (fresh) jobs.push_back({file, safe_stem(file, stems)});
      (r == &a ? jobs[it->second].in_a : jobs[it->second].in_b) = true;
    }
  fs::create_directories(staging / "figures");
  // Decoding, hashing and diffing are independent per figure: one task each. A stop
  // request starts no further figure, and each figure looks at it between its steps.
  core::TaskPoolOptions pool;
  pool.stop = &core::interrupt_flag();
  pool.stop_on_error = true;
  const bool finished = core::run_tasks(
      jobs.size(), [&](std::size_t i) { compare_figure(a, b, o, staging, jobs[i]); }, pool);
  core::throw_if_interrupted();
  if (!finished) throw OutputError("compare: the figures were not all compared");
  json out = json::array();
  for (FigureJob& j : jobs) out.push_back(std::move(j.result));
  return out;
}

// ---- numbers ---------------------------------------------------------------------------

double number_or_nan(const json& j) {
  return j.is_number() ? j.get<double>() : std::nan("");
}

json compare_cases(const Report& a, const Report& b, const CompareOptions& o) {
  std::map<std::string, std::pair<json, json>> cases;
  std::vector<std::string> order;
  for (const Report* r : {&a, &b}) {
    const json list = value_or_null(r->summary, "cases");
    if (!list.is_array()) continue;
    for (const json& c : list) {
      const std::string key = text_of(value_or_null(c, "name")) + " | " +
                              text_of(value_or_null(c, "solver")) + " | " +
                              text_of(value_or_null(c, "softness"));
      if (!cases.count(key)) order.push_back(key);
      (r == &a ? cases[key].first : cases[key].second) = c;
    }
  }
  json out = json::array();
  for (const std::string& key : order) {
    const auto& [ca, cb] = cases[key];
    const double ga = number_or_nan(value_or_null(ca, "growth_ratio"));
    const double gb = number_or_nan(value_or_null(cb, "growth_ratio"));
    const double rel = ga == gb ? 0.0 : std::fabs(gb / ga - 1);
    const bool phase_changed = value_or_null(ca, "phase") != value_or_null(cb, "phase");
    const bool exceeds = ca.is_null() || cb.is_null() || phase_changed || !(rel <= o.growth_rel);
    out.push_back({{"case", key},
                   {"baseline_phase", value_or_null(ca, "phase")},
                   {"new_phase", value_or_null(cb, "phase")},
                   {"baseline_growth_ratio", value_or_null(ca, "growth_ratio")},
                   {"new_growth_ratio", value_or_null(cb, "growth_ratio")},
                   {"relative_change", std::isfinite(rel) ? json(rel) : json()},
                   {"phase_changed", phase_changed},
                   {"exceeds", exceeds}});
  }
  return out;
}

// phase.csv: the axis columns, then "phase". Cell key: the axis values as written.
bool parse_phase_csv(const std::string& text, std::vector<std::string>& axes,
                     std::map<std::string, std::string>& cells) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return false;
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  const auto at = std::find(header.begin(), header.end(), "phase");
  if (at == header.end()) return false;
  const std::size_t n = at - header.begin();
  axes.assign(header.begin(), at);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ls(line);
    std::string key, field;
    for (std::size_t i = 0; i < n && std::getline(ls, field, ','); ++i)
      key += (i ? "," : "") + field;
    if (!std::getline(ls, field, ',')) return false;
    cells[key] = field;
  }
  return true;
}

json compare_phase_map(const Report& a, const Report& b, const std::string& name,
                       const std::string& file, Problems& problems) {
  json out{{"map", name}, {"file", "data/" + file}};
  Problems unreadable;  // a file there that cannot be read is a problem even if the other lacks it
  const std::optional<std::string> ta = data_file(a, file, false, unreadable);
  const std::optional<std::string> tb = data_file(b, file, false, unreadable);
  for (const std::string& line : unreadable.lines) problems.add(line);
  if (!ta && !tb && unreadable.lines.empty()) return json();  // neither report has this map
  std::vector<std::string> axes_a, axes_b;
  std::map<std::string, std::string> ca, cb;
  const bool ok_a = ta && parse_phase_csv(*ta, axes_a, ca);
  const bool ok_b = tb && parse_phase_csv(*tb, axes_b, cb);
  if (!ok_a || !ok_b) {
    std::string why;
    for (const auto& [ok, text, label] :
         {std::tuple{ok_a, ta.has_value(), a.label}, std::tuple{ok_b, tb.has_value(), b.label}}) {
      if (ok) continue;
      why += (why.empty() ? "" : "; ") + label + " data/" + file +
             (text ? " is malformed (no \"phase\" column, or a row without one)" : " is missing");
    }
    if (unreadable.lines.empty()) problems.add(why);
    out["error"] = why;
    out["exceeds"] = true;
    return out;
  }
  json changed = json::array();
  long long only_a = 0, only_b = 0;
  for (const auto& [key, phase] : ca) {
    const auto it = cb.find(key);
    if (it == cb.end()) {
      ++only_a;
      continue;
    }
    if (it->second == phase) continue;
    json at = json::object();
    std::stringstream ks(key);
    std::string v;
    for (std::size_t i = 0; i < axes_a.size() && std::getline(ks, v, ','); ++i) at[axes_a[i]] = v;
    changed.push_back({{"at", at}, {"baseline", phase}, {"new", it->second}});
  }
  for (const auto& [key, phase] : cb) only_b += !ca.count(key);
  out["cells"] = ca.size();
  out["changed"] = changed.size();
  out["cells_changed"] = changed;
  out["cells_only_in_baseline"] = only_a;
  out["cells_only_in_new"] = only_b;
  out["exceeds"] = !changed.empty() || only_a || only_b || axes_a != axes_b;
  return out;
}

json estimate_row(const std::string& method, const std::string& scope, const std::string& param,
                  const json& ea, const json& eb, const CompareOptions& o) {
  const double va = number_or_nan(value_or_null(ea, "value"));
  const double vb = number_or_nan(value_or_null(eb, "value"));
  const double s = number_or_nan(value_or_null(ea, "sigma"));
  double change = va == vb ? 0.0 : std::fabs(vb - va) / s;
  if (!(s > 0) && va != vb) change = INFINITY;  // no sigma: any change is beyond it
  return {{"method", method},
          {"scope", scope},
          {"parameter", param},
          {"baseline", value_or_null(ea, "value")},
          {"new", value_or_null(eb, "value")},
          {"sigma", value_or_null(ea, "sigma")},
          {"change_sigma", std::isfinite(change) ? json(change) : json()},
          {"exceeds", !(change <= o.sigma)}};
}

const std::vector<std::string> kEstimates = {"alpha", "beta", "dHc_mm", "gamma_a", "gamma_b"};

// data/fit.json's "methods" of one report, or null with the reason in `problems`.
json fit_methods(const Report& r, Problems& problems) {
  const std::optional<std::string> text = data_file(r, "fit.json", true, problems);
  if (!text) return json();
  try {
    const json methods = value_or_null(json::parse(*text), "methods");
    if (methods.is_object()) return methods;
    problems.add(r.label + " data/fit.json has no \"methods\" object");
  } catch (const json::exception& e) {
    problems.add(r.label + " data/fit.json: malformed JSON (" + e.what() + ")");
  }
  return json();
}

json compare_fits(const Report& a, const Report& b, const CompareOptions& o, Problems& problems) {
  json out = json::array();
  const json ma = value_or_null(value_or_null(a.summary, "vehicle"), "methods");
  const json mb = value_or_null(value_or_null(b.summary, "vehicle"), "methods");
  if (ma.is_object())
    for (const auto& [method, ea] : ma.items())
      for (const std::string& p : kEstimates)
        if (ea.contains(p))
          out.push_back(estimate_row(method, "vehicle", p, ea[p],
                                     value_or_null(value_or_null(mb, method), p), o));
  // Each load's estimates, from data/fit.json: a report without a readable one cannot be
  // compared on them, and says so (bad input), rather than counting nothing as "same".
  const json la = fit_methods(a, problems), lb = fit_methods(b, problems);
  if (la.is_null() || lb.is_null()) return out;
  for (const auto& [method, m] : la.items()) {
    const json loads_a = value_or_null(m, "loads");
    const json loads_b = value_or_null(value_or_null(lb, method), "loads");
    if (!loads_a.is_array()) continue;
    for (const json& load : loads_a) {
      const json mass = value_or_null(load, "mass_kg");
      json other;
      if (loads_b.is_array())
        for (const json& l : loads_b)
          if (value_or_null(l, "mass_kg") == mass) other = l;
      const std::string scope = "load " + text_of(mass) + " kg";
      for (const std::string& p : kEstimates)
        if (load.contains(p))
          out.push_back(estimate_row(method, scope, p, load[p], value_or_null(other, p), o));
    }
  }
  return out;
}

// ---- the page --------------------------------------------------------------------------
//
// compare.json (c) as the view of templates/compare_html.mustache: the same engine, and the
// same escaping, as the report's page.

using kainjow::mustache::data;

// A number as the page prints it: 6 significant digits; an em dash for none.
std::string num(const json& j) {
  if (!j.is_number()) return j.is_null() ? "\u2014" : text_of(j);
  return core::formatted("%.6g", j.get<double>());
}

std::string verdict_text(int status) {
  return status == 0 ? "same" : status == 1 ? "changed" : "bad input";
}

std::string row_class(const json& j) {
  return j.value("exceeds", false) ? "x" : "ok";
}

// A table row of `j`: its class, the texts and the numbers of the keys named (absent ones
// as "(absent)" and an em dash).
data row_of(const json& j, std::initializer_list<const char*> texts,
            std::initializer_list<const char*> numbers) {
  data row;
  row.set("row_class", row_class(j));
  for (const char* k : texts) row.set(k, text_of(value_or_null(j, k)));
  for (const char* k : numbers) row.set(k, num(value_or_null(j, k)));
  return row;
}

template <class Row>
data list_of(const json& items, Row row) {
  data list{data::type::list};
  for (const json& item : items) list.push_back(row(item));
  return list;
}

data key_rows(const json& differences) {
  return list_of(differences, [](const json& d) {
    data row;
    row.set("key", text_of(d["key"]));
    row.set("baseline", text_of(d["baseline"]));
    row.set("new", text_of(d["new"]));
    return row;
  });
}

data figure_images(const json& figures) {
  data list{data::type::list};
  for (const json& f : figures) {
    if (f["status"] == "same" || !f.contains("baseline_image")) continue;
    data images{data::type::list};
    for (const char* k : {"baseline_image", "new_image", "diff_image"}) {
      if (!f.contains(k) || f[k].is_null()) continue;
      const std::string label = k == std::string("diff_image")
                                    ? "difference (red: changed pixels)"
                                    : std::string(k).substr(0, std::string(k).find('_'));
      data image;
      image.set("src", text_of(f[k]));
      image.set("label", label);
      images.push_back(image);
    }
    data item;
    item.set("file", text_of(f["file"]));
    item.set("images", images);
    list.push_back(item);
  }
  return list;
}

data phase_map_item(const json& m) {
  data item;
  item.set("map", text_of(m["map"]));
  if (m.contains("error")) {
    item.set("error", text_of(m["error"]));
    return item;
  }
  item.set("row_class", row_class(m));
  item.set("changed", std::to_string(m["changed"].get<long long>()));
  item.set("cells", std::to_string(m["cells"].get<long long>()));
  if (m["cells_only_in_baseline"] != 0 || m["cells_only_in_new"] != 0) {
    item.set("grids_differ", true);
    item.set("only_in_baseline", std::to_string(m["cells_only_in_baseline"].get<long long>()));
    item.set("only_in_new", std::to_string(m["cells_only_in_new"].get<long long>()));
  }
  item.set("has_changed_cells", m["changed"] != 0);
  item.set("cells_changed", list_of(m["cells_changed"], [](const json& cell) {
             std::string at;
             for (const auto& [axis, v] : cell["at"].items())
               at += (at.empty() ? "" : ", ") + axis + " = " + text_of(v);
             data row;
             row.set("at", at);
             row.set("baseline", text_of(cell["baseline"]));
             row.set("new", text_of(cell["new"]));
             return row;
           }));
  return item;
}

std::string page(const json& c) {
  data view;
  view.set("verdict", text_of(c["verdict"]));
  view.set("baseline", text_of(c["baseline"]));
  view.set("new", text_of(c["new"]));
  view.set("summary", text_of(c["summary"]));
  for (const char* t : {"figure_rms", "sigma", "growth_rel"}) view.set(t, num(c["thresholds"][t]));

  view.set("has_problems", !c["problems"].empty());
  view.set("problems", list_of(c["problems"], [](const json& p) { return data(text_of(p)); }));

  const json& cfg = c["config"];
  const bool same = cfg["same"].get<bool>();
  view.set("config_same", same);
  view.set("config_sha256", text_of(cfg["new_sha256"]));
  view.set("config_not_compared", !same && cfg["differences"].empty());
  view.set("has_config_differences", !same && !cfg["differences"].empty());
  view.set("config_differences", key_rows(cfg["differences"]));
  view.set("has_versions", !c["versions"].empty());
  view.set("versions", key_rows(c["versions"]));

  view.set("figures", list_of(c["figures"], [](const json& f) {
             data row = row_of(f, {"file", "status"},
                               {"rms", "max_channel_difference", "differing_pixels"});
             if (f.contains("error")) row.set("error", text_of(f["error"]));
             return row;
           }));
  view.set("figure_images", figure_images(c["figures"]));

  view.set("cases", list_of(c["cases"], [](const json& k) {
             data row = row_of(k, {"case", "baseline_phase"},
                               {"baseline_growth_ratio", "new_growth_ratio", "relative_change"});
             if (k["phase_changed"].get<bool>()) row.set("new_phase", text_of(k["new_phase"]));
             return row;
           }));
  view.set("phase_maps", list_of(c["phase_maps"], phase_map_item));

  long long fits_changed = 0;
  data fits{data::type::list};
  for (const json& e : c["fits"]) {
    if (e["baseline"] == e["new"]) continue;
    ++fits_changed;
    fits.push_back(
        row_of(e, {"method", "scope", "parameter"}, {"baseline", "new", "sigma", "change_sigma"}));
  }
  view.set("fit_estimates", std::to_string(c["fits"].size()));
  view.set("fits_changed", std::to_string(fits_changed));
  view.set("has_fits_changed", fits_changed > 0);
  view.set("fits", fits);

  kainjow::mustache::mustache page{std::string(templates::compare_html)};
  if (!page.is_valid()) throw std::logic_error("compare template: " + page.error_message());
  const std::string html = page.render(view);
  if (!page.is_valid()) throw std::logic_error("compare template: " + page.error_message());
  return html;
}

// ---- the verdict -----------------------------------------------------------------------

long long count_if_exceeds(const json& list) {
  long long n = 0;
  for (const json& j : list) n += j.value("exceeds", false);
  return n;
}

// The one line for stdout. With bad input it leads with what could not be compared, and
// counts the figures beyond RMS among those that were compared, not among all.
std::string summary_line(const json& c, const CompareOptions& o, int status,
                         const std::vector<std::string>& problems) {
  long long figures_changed = 0, figures_bad = 0, cells_changed = 0;
  for (const json& f : c["figures"]) {
    figures_bad += f["status"] == "error";
    figures_changed += f["exceeds"] && f["status"] != "error";
  }
  for (const json& m : c["phase_maps"]) cells_changed += m.value("changed", 0LL);
  const long long compared = static_cast<long long>(c["figures"].size()) - figures_bad;
  std::ostringstream s;
  s << "compare: " << verdict_text(status) << ": ";
  if (status == 2) {
    s << problems.size() << (problems.size() == 1 ? " input" : " inputs")
      << " could not be compared (" << figures_bad << " of " << c["figures"].size()
      << " figures); of the rest, ";
  }
  s << figures_changed << " of " << compared << " figures beyond RMS " << o.figure_rms << ", "
    << count_if_exceeds(c["cases"]) << " of " << c["cases"].size() << " cases, " << cells_changed
    << " phase-map cells, " << count_if_exceeds(c["fits"]) << " fit estimates beyond " << o.sigma
    << " sigma; configuration ";
  if (!c["config"]["compared_keys"])
    s << "not compared key by key";
  else if (c["config"]["same"])
    s << "same";
  else
    s << "differs (" << c["config"]["differences"].size() << " keys)";
  return s.str();
}

}  // namespace

CompareResult run_compare(const CompareOptions& o) {
  for (double t : {o.figure_rms, o.sigma, o.growth_rel})
    if (!(t >= 0) || !std::isfinite(t))
      throw CompareInputError("compare: thresholds must be finite and >= 0");
  const Report a = load_report(o.baseline, "baseline");
  const Report b = load_report(o.candidate, "new");
  if (a.files.root() == b.files.root())
    throw CompareInputError(o.candidate + ": is the same report as the baseline " + o.baseline +
                            " (" + a.files.root().string() + "); nothing to compare");
  // Before any work: --out is replaced whole, so it must be a compare page of ours, and
  // neither report nor anything inside one.
  const std::string target = core::check_directory_target(
      o.out_dir, core::kCompareDirectory, {a.files.root().string(), b.files.root().string()}, "");
  const core::NewDirectoryGuard new_parent(target);

  json c;
  c["tool"] = kTool;
  c["version"] = program_version();
  c["baseline"] = o.baseline;
  c["new"] = o.candidate;
  c["thresholds"] = {
      {"figure_rms", o.figure_rms}, {"sigma", o.sigma}, {"growth_rel", o.growth_rel}};
  Problems problems;
  c["config"] = compare_config(a, b, problems);
  c["versions"] = compare_versions(a, b);

  const std::string staging = make_staging_directory(target);
  try {
    c["figures"] = compare_figures(a, b, o, staging);
    c["cases"] = compare_cases(a, b, o);
    json maps = json::array();
    for (const auto& [name, file] : {std::pair<std::string, std::string>{"height", "phase.csv"},
                                     {"settlement", "phase_settlement.csv"}}) {
      json m = compare_phase_map(a, b, name, file, problems);
      if (!m.is_null()) maps.push_back(m);
    }
    c["phase_maps"] = maps;
    c["fits"] = compare_fits(a, b, o, problems);

    for (const json& f : c["figures"])
      if (f["status"] == "error")
        problems.add(f["file"].get<std::string>() + ": " + f["error"].get<std::string>());
    const bool exceeds = !c["config"]["same"] || count_if_exceeds(c["figures"]) ||
                         count_if_exceeds(c["cases"]) || count_if_exceeds(maps) ||
                         count_if_exceeds(c["fits"]);
    CompareResult result;
    result.status = !problems.lines.empty() ? 2 : exceeds ? 1 : 0;
    result.summary = summary_line(c, o, result.status, problems.lines);
    std::string bad;
    for (const std::string& p : problems.lines) bad += (bad.empty() ? "" : "; ") + p;
    if (!bad.empty()) result.bad_input = "compare: cannot compare " + bad;
    c["verdict"] = verdict_text(result.status);
    c["exit_status"] = result.status;
    c["summary"] = result.summary;
    c["problems"] = problems.lines;
    write_files_atomic({{(fs::path(staging) / "compare.json").string(), c.dump(1) + "\n"},
                        {(fs::path(staging) / "index.html").string(), page(c)}});
    core::write_directory_marker(staging, core::kCompareDirectory);
    core::throw_if_interrupted();  // the last moment the previous page can still be kept
    core::check_directory_target(o.out_dir, core::kCompareDirectory,
                                 {a.files.root().string(), b.files.root().string()}, "");
    replace_directory(staging, target);
    result.index_html = (fs::path(o.out_dir) / "index.html").string();
    return result;
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staging, ec);
    throw;
  }
}

}  // namespace washboard::report
