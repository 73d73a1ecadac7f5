#include "vantage/canvas/canvas.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <numbers>
#include <stdexcept>

namespace vantage::canvas {
namespace {

cairo_status_t AppendBytes(void* closure, const unsigned char* data,
                           unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::runtime_error CairoError(const std::string& what, cairo_status_t status) {
  return std::runtime_error(what + ": " + cairo_status_to_string(status));
}

}  // namespace

Canvas::Canvas(Format format, double width, double height) : format_(format) {
  switch (format) {
    case Format::kSvg:
      surface_ = cairo_svg_surface_create_for_stream(AppendBytes, &bytes_, width, height);
      break;
    case Format::kPdf:
      surface_ = cairo_pdf_surface_create_for_stream(AppendBytes, &bytes_, width, height);
      break;
    case Format::kPng:
      surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(width),
                                            static_cast<int>(height));
      break;
  }
  // On failure cairo returns objects in an error state (never null); drawing on
  // them does nothing and Finish() reports the error.
  cr_ = cairo_create(surface_);
}

Canvas::~Canvas() {
  if (cr_ != nullptr) cairo_destroy(cr_);
  if (surface_ != nullptr) cairo_surface_destroy(surface_);
}

std::string Canvas::Finish(const std::string& what) {
  if (cr_ == nullptr) throw std::logic_error(what + ": Canvas::Finish called twice");
  const cairo_status_t draw_status = cairo_status(cr_);
  cairo_destroy(cr_);
  cr_ = nullptr;
  if (draw_status != CAIRO_STATUS_SUCCESS) throw CairoError(what, draw_status);
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (format_ == Format::kPng)
    status = cairo_surface_write_to_png_stream(surface_, AppendBytes, &bytes_);
  cairo_surface_finish(surface_);  // flushes an SVG or PDF stream into bytes_
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface_);
  cairo_surface_destroy(surface_);
  surface_ = nullptr;
  if (status != CAIRO_STATUS_SUCCESS) throw CairoError(what, status);
  return std::move(bytes_);
}

void SetColour(cairo_t* cr, const Rgb& c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void SelectFont(cairo_t* cr, const char* family, double size, bool bold) {
  cairo_select_font_face(cr, family, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

cairo_text_extents_t TextExtents(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e;
}

double TextWidth(cairo_t* cr, const std::string& text) {
  return TextExtents(cr, text).x_advance;
}

void ShowText(cairo_t* cr, double x, double y, const std::string& text, double align_x,
              double align_y) {
  const cairo_text_extents_t e = TextExtents(cr, text);
  cairo_move_to(cr, x - align_x * e.x_advance, y - align_y * e.y_bearing);
  cairo_show_text(cr, text.c_str());
}

void Polyline(cairo_t* cr, const std::vector<Eigen::Vector2d>& points, bool close) {
  if (points.empty()) return;
  cairo_move_to(cr, points[0].x(), points[0].y());
  for (size_t i = 1; i < points.size(); ++i)
    cairo_line_to(cr, points[i].x(), points[i].y());
  if (close) cairo_close_path(cr);
}

void Circle(cairo_t* cr, double x, double y, double radius) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, radius, 0.0, 2.0 * std::numbers::pi);
}

void SetDash(cairo_t* cr, double on, double off) {
  const double pattern[2] = {on, off};
  cairo_set_dash(cr, pattern, 2, 0.0);
}

void NoDash(cairo_t* cr) { cairo_set_dash(cr, nullptr, 0, 0.0); }

}  // namespace vantage::canvas
