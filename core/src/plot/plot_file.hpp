// The project's figures drawn through PLplot's C API, one file at a time. PLplot calls exit() on the
// errors it cannot handle (a file it cannot open, an unknown device), so everything it would fail on is
// checked first and reported as an exception instead: the output file is opened here and handed over
// with plsfile(), which also keeps PLplot from reading "%n" in a path as a family-file pattern.
// PLplot's state is global: figures are drawn one at a time in the whole process, and the caller's own
// current stream, if any, is left untouched.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace haptel::plot {

// One palette for every figure (cmap0 indices).
enum Colour : int {
  kWhite,
  kBlack,
  kSlate,
  kSW,
  kSN,
  kHW,
  kHN,
  kSoftFill,
  kSoftLine,
  kHardFill,
  kHardLine,
  kHand,
  kArm,
  kPath,
  kGrey,
  kGreen,
  kOrange,
  kPurple,
  kColourCount
};

// Draws one figure as dir/stem.svg (PLplot's own svg driver keeps text as <text>, where svgcairo would
// turn it into glyph outlines) and, when `png`, as dir/stem.png. The page is `width` x `height` pixels
// for the PNG and points for the SVG. `draw` runs once per file, with the page set up and advanced.
// Throws std::runtime_error naming the file when it cannot be written or PLplot wrote nothing.
void write_figure(const std::string& dir, const std::string& stem, int width, int height,
                  const std::function<void()>& draw, bool png = true);

// The character height, relative to the pages' base size.
void text_size(double relative);
// Text from the caller as it is ('#' starts PLplot's escapes).
std::string plain_text(const std::string& s);
void polyline(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace haptel::plot
