#pragma once
// The one cairo drawing kit of Vantage (the report's plan drawings and coverage
// maps, the runtime's simulation plots): an in-memory SVG, PDF or PNG surface
// with its context, released on every path, and the primitives every drawing
// repeats. Internal to the drawing modules (report, runtime_plots); the runtime
// itself links no drawing library.
//
// The helpers issue exactly the cairo calls named in their comments, nothing
// more: in particular ShowText leaves cairo's current point at the end of the
// text (as cairo_show_text does), so a path begun after it joins it unless the
// caller starts a new one.

#include <cairo.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace vantage::canvas {

enum class Format { kSvg, kPdf, kPng };

// A colour with components in [0, 1].
struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
};

// A drawing in memory. SVG and PDF sizes are in points (cairo's user units),
// PNG sizes in pixels (truncated to whole pixels). Not copyable or movable (the
// surface writes into the object).
class Canvas {
 public:
  Canvas(Format format, double width, double height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  Format format() const { return format_; }
  // The context to draw with; null after Finish().
  cairo_t* cr() const { return cr_; }
  // For format-specific settings (cairo_svg_surface_*, cairo_pdf_surface_*);
  // null after Finish().
  cairo_surface_t* surface() const { return surface_; }

  // Ends the drawing and returns the file's bytes (the SVG or PDF stream, or the
  // encoded PNG). Throws std::runtime_error("<what>: <cairo's message>") when
  // the context or the surface is in an error state. Call at most once.
  std::string Finish(const std::string& what);

 private:
  Format format_;
  std::string bytes_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

// cairo_set_source_rgba(c, alpha).
void SetColour(cairo_t* cr, const Rgb& c, double alpha = 1.0);

// cairo_select_font_face(family, normal slant, bold or normal weight) and
// cairo_set_font_size(size).
void SelectFont(cairo_t* cr, const char* family, double size, bool bold = false);

// The extents of `text` in the current font.
cairo_text_extents_t TextExtents(cairo_t* cr, const std::string& text);
// The advance of `text` in the current font.
double TextWidth(cairo_t* cr, const std::string& text);

// Shows `text` in the current font and source from (x - align_x * advance,
// y - align_y * y_bearing): align_x 0 starts it at x, 0.5 centres it, 1 ends it
// there; align_y 0 puts its baseline at y, 1 its top (the ink's) at y.
void ShowText(cairo_t* cr, double x, double y, const std::string& text,
              double align_x = 0.0, double align_y = 0.0);

// A path through `points` (cairo_move_to the first, cairo_line_to the rest),
// closed when `close`; nothing for no points. Not stroked or filled.
void Polyline(cairo_t* cr, const std::vector<Eigen::Vector2d>& points, bool close);

// A full circle as a sub-path of its own (cairo_new_sub_path, then cairo_arc:
// without the former the arc would join the current point).
void Circle(cairo_t* cr, double x, double y, double radius);

// A dash pattern of `on`, `off` (user units; offset 0), and back to solid lines.
void SetDash(cairo_t* cr, double on, double off);
void NoDash(cairo_t* cr);

}  // namespace vantage::canvas
