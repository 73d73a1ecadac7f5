// `vantage export SCENE LAYOUT --format csv|svg|pdf|json|html -o FILE`: what the
// installers get: a CSV table, a to-scale SVG plan, a PDF installer pack (plan +
// one mounting sheet per camera), the JSON layout itself or a self-contained
// HTML 3-D view.

#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/layout/layout_io.hpp"
#include "vantage/report/export.hpp"
#include "vantage/report/html_export.hpp"
#include "verbs.hpp"

namespace vantage::cli {
namespace {

struct ExportArgs {
  std::string scene_path;
  std::string layout_path;
  std::string format;  // empty: from the output's extension
  std::string output;  // empty or "-": stdout (csv, json only)
  std::string paper = "a4";
  std::vector<double> heights;
  bool no_coverage_map = false;
  bool no_occlusion = false;
  std::string title;
};

std::string Extension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return path.substr(dot + 1);
}

int RunExport(const ExportArgs& a) {
  const bool to_stdout = a.output.empty() || a.output == "-";
  std::string format_name = a.format;
  if (format_name.empty()) {
    if (to_stdout)
      throw vantage::InputError("vantage export", 0, "--format",
                                "give --format (csv, svg, pdf, json, html) or an output "
                                "file with one of these extensions");
    format_name = Extension(a.output);
  }
  const std::optional<report::ExportFormat> format =
      report::ParseExportFormat(format_name);
  if (!format)
    throw vantage::InputError(a.format.empty() ? a.output : "vantage export", 0,
                              "--format",
                              "unknown export format (got \"" + format_name +
                                  "\", expected csv, svg, pdf, json or html)");
  if (to_stdout &&
      (*format == report::ExportFormat::kSvg || *format == report::ExportFormat::kPdf ||
       *format == report::ExportFormat::kHtml))
    throw vantage::InputError("vantage export", 0, "-o",
                              std::string("the ") + report::ToString(*format) +
                                  " export needs an output file (-o FILE)");
  if (*format == report::ExportFormat::kHtml && !report::HtmlViewAvailable())
    throw vantage::InputError("vantage export", 0, "--format",
                              "this build has no html export (libjs-three was missing "
                              "when it was configured)");
  report::ExportOptions options;
  options.paper = a.paper == "a3" ? report::PaperSize::kA3 : report::PaperSize::kA4;
  options.footprint_heights_m = a.heights;
  options.coverage_map = !a.no_coverage_map;
  options.occlusion = !a.no_occlusion;
  options.title = a.title;
  options.layout_name = a.layout_path;
  if (const std::string why = options.validate(); !why.empty())
    throw vantage::InputError("vantage export", 0, "--heights", why);

  const geometry::Scene scene = geometry::LoadScene(a.scene_path);
  const layout::Layout layout = layout::LoadLayout(a.layout_path, &scene);
  if (to_stdout) {
    std::cout << (*format == report::ExportFormat::kCsv ? report::ExportCsv(scene, layout)
                                                        : layout::ToJson(layout));
    return kExitOk;
  }
  const size_t max_cameras =
      *format == report::ExportFormat::kPdf    ? report::kMaxPdfCameras
      : *format == report::ExportFormat::kSvg  ? report::kMaxSvgCameras
      : *format == report::ExportFormat::kHtml ? report::kMaxHtmlCameras
                                               : SIZE_MAX;
  if (layout.cameras.size() > max_cameras)
    throw vantage::InputError(a.layout_path, 0, "cameras",
                              std::string("the ") + report::ToString(*format) +
                                  " export draws at most " + std::to_string(max_cameras) +
                                  " cameras (got " +
                                  std::to_string(layout.cameras.size()) +
                                  "); export csv or json, or split the layout by room");
  report::ExportLayout(scene, layout, *format, a.output, options);
  std::cerr << "wrote " << a.output << " (" << report::ToString(*format) << ", "
            << layout.cameras.size() << " cameras"
            << (*format == report::ExportFormat::kPdf
                    ? ", " + std::to_string(layout.cameras.size() + 1) +
                          (layout.cameras.empty() ? " page" : " pages")
                    : std::string())
            << ")\n";
  return kExitOk;
}

}  // namespace

Verb AddExportVerb(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Installer exports of a layout: csv (one row per camera), svg (to-scale plan), pdf "
      "(plan + one mounting sheet per camera), json (the layout file), html (a "
      "self-contained 3-D view: room, rails, coverage colours, cameras and their "
      "reduced FOV, to orbit and click)");
  cmd->add_option("SCENE", args->scene_path, "scene file (YAML)")->required();
  cmd->add_option("LAYOUT", args->layout_path, "layout file (JSON)")->required();
  cmd->add_option("--format,-f", args->format,
                  "csv, svg, pdf, json or html (default: the output file's extension)");
  cmd->add_option("--output,-o", args->output,
                  "output file, written atomically; '-' or none: stdout (csv, json)")
      ->type_name("FILE");
  cmd->add_option("--paper", args->paper, "plan page size, landscape (default a4)")
      ->check(CLI::IsMember({"a4", "a3"}));
  cmd->add_option(
         "--heights", args->heights,
         "heights (m) of the reduced-FOV footprints, up to 3 (default: the ROI's "
         "lowest and highest)")
      ->delimiter(',')
      ->type_name("H,...");
  cmd->add_flag("--no-coverage-map", args->no_coverage_map,
                "do not compute or draw the coverage colour map");
  cmd->add_flag(
      "--no-occlusion", args->no_occlusion,
      "coverage map by the FOV test only, even when the scene asks for occlusion");
  cmd->add_option("--title", args->title,
                  "title of the plan (default: the scene's name)");
  return {cmd, [args] { return RunExport(*args); }};
}

}  // namespace vantage::cli
