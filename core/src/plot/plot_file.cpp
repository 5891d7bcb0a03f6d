#include "plot/plot_file.hpp"

#include <plplot/plplot.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <utility>

#if defined(__SANITIZE_ADDRESS__)
// Fontconfig (under PLplot's cairo driver) fills a font cache the first time text is laid out and never
// frees it: the same few hundred blocks however many figures are drawn. LeakSanitizer would fail every
// sanitized program that draws a figure at exit; only that library is named, so a leak of ours is
// still reported.
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
#endif

namespace haptel::plot {

namespace {

constexpr std::array<std::array<PLINT, 3>, kColourCount> kPalette{{
    {255, 255, 255},
    {0, 0, 0},
    {55, 55, 80},  // background, axes and text, subject dots
    {72, 120, 207},
    {166, 196, 236},  // SW, SN: soft in blue, N lighter
    {214, 95, 95},
    {242, 177, 177},  // HW, HN: hard in red, N lighter
    {205, 232, 200},
    {60, 140, 60},  // soft obstacle fill, outline
    {215, 215, 215},
    {70, 70, 70},  // hard obstacle fill, outline
    {220, 40, 30},
    {30, 80, 220},
    {0, 0, 0},  // hand contact, arm contact, hand path
    {150, 150, 150},
    {40, 160, 70},
    {240, 150, 30},
    {140, 60, 170},  // further series
}};

// PLplot's default character height suits a page a few hundred pixels wide; these pages are larger.
constexpr double kTextScale = 0.72;

// PLplot's state is global: one figure at a time in the whole process.
std::mutex& plplot_mutex() {
  static std::mutex m;
  return m;
}

bool has_device(const std::string& device) {
  // plgDevs fills caller-owned arrays; PLplot 5.15 has well under 64 devices.
  std::array<const char*, 64> menu{}, names{};
  const char** menu_p = menu.data();
  const char** names_p = names.data();
  int n = static_cast<int>(names.size());
  plgDevs(&menu_p, &names_p, &n);
  return std::any_of(names.begin(), names.begin() + std::min<int>(n, names.size()),
                     [&](const char* d) { return d && device == d; });
}

// One PLplot stream drawing into one file; ending it hands the caller's own current stream back.
class PlotFile {
 public:
  PlotFile(const std::string& path, const std::string& device, PLINT width, PLINT height) {
    if (!has_device(device))
      throw std::runtime_error(path + ": PLplot has no '" + device + "' device (is plplot-driver-cairo installed?)");
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    plgstrm(&previous_);
    PLINT own = 0;
    plmkstrm(&own);
    plsdev(device.c_str());
    plsfile(f);  // PLplot closes it at plend1()
    plspage(0, 0, width, height, 0, 0);
    plscmap0(column(0).data(), column(1).data(), column(2).data(), kColourCount);
    plinit();
    pladv(0);
    text_size(1.0);
  }
  ~PlotFile() {
    plend1();
    plsstrm(previous_);
  }
  PlotFile(const PlotFile&) = delete;
  PlotFile& operator=(const PlotFile&) = delete;

 private:
  static std::array<PLINT, kColourCount> column(int c) {
    std::array<PLINT, kColourCount> out{};
    for (int i = 0; i < kColourCount; ++i) out[i] = kPalette[i][c];
    return out;
  }
  PLINT previous_ = 0;
};

// Draws one figure twice: as SVG (PLplot's own driver keeps text as <text>, where svgcairo would turn
// it into glyph outlines) and as PNG. The page is in pixels for the PNG and in points for the SVG.
void write_figure_files(const std::string& dir, const std::string& stem, PLINT width, PLINT height,
                        const std::function<void()>& draw, bool png) {
  std::lock_guard lock(plplot_mutex());
  for (const auto& [ext, device] : {std::pair{".svg", "svg"}, std::pair{".png", "pngcairo"}}) {
    if (!png && std::string(ext) == ".png") continue;
    const std::string path = (std::filesystem::path(dir) / (stem + ext)).string();
    {
      PlotFile file(path, device, width, height);
      draw();
    }
    std::error_code ec;
    if (std::filesystem::file_size(path, ec) == 0 || ec)
      throw std::runtime_error(path + ": PLplot wrote nothing" + (ec ? ": " + ec.message() : std::string()));
  }
}

}  // namespace

void write_figure(const std::string& dir, const std::string& stem, int width, int height,
                  const std::function<void()>& draw, bool png) {
  write_figure_files(dir, stem, width, height, draw, png);
}

void text_size(double relative) { plschr(0, kTextScale * relative); }

std::string plain_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

void polyline(const std::vector<double>& x, const std::vector<double>& y) {
  plline(static_cast<PLINT>(x.size()), x.data(), y.data());
}

}  // namespace haptel::plot
