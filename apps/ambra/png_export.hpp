#pragma once

// PNG versions of the SVG figures (`--format png|both`), rendered with librsvg and cairo.

#include <string>

namespace ambra::cli {

/// The SVG document rendered to a PNG image at `scale` × its intrinsic size (2 gives slides a
/// sharp 1520-pixel-wide plot). `name` only labels errors. Throws UsageError when librsvg cannot
/// read the document or cairo cannot encode the image.
std::string render_png(const std::string& svg, const std::string& name, double scale = 2.0);

/// Checks a --format value: "svg", "png" or "both". Throws UsageError otherwise.
void check_figure_format(const std::string& format);

}  // namespace ambra::cli
