// Fig. 9 and Fig. 10 from small synthetic data: the files exist and are what they claim to be, the text
// is in the SVG, and the PNG's pixels follow the data (bar heights, marker positions, round circles).
#include "study/figures.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace haptel::study {
namespace {

namespace fs = std::filesystem;

// The palette's fills in figures.cpp, as OpenCV's BGR.
const cv::Vec3b kSW{207, 120, 72}, kSN{236, 196, 166}, kHW{95, 95, 214}, kHN{177, 177, 242};
const cv::Vec3b kSoftFill{200, 232, 205}, kHardFill{215, 215, 215};
const cv::Vec3b kHandContact{30, 40, 220}, kArmContact{220, 80, 30};

class StudyFigures : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("haptel_figures_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir(const std::string& sub = "") const {
    const fs::path p = sub.empty() ? dir_ : dir_ / sub;
    fs::create_directories(p);
    return p.string();
  }
  fs::path dir_;
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The SVG's text content: tags dropped, then PLplot's numeric character references (it writes every
// character as &#xNN;) decoded. Non-ASCII characters become '?', the tests look for ASCII only.
std::string svg_text(const std::string& svg) {
  std::string no_tags;
  bool in_tag = false;
  for (char c : svg) {
    if (c == '<') in_tag = true;
    if (!in_tag) no_tags += c;
    if (c == '>') in_tag = false;
  }
  std::string out;
  for (std::size_t i = 0; i < no_tags.size(); ++i) {
    const std::size_t end = no_tags.compare(i, 3, "&#x") == 0 ? no_tags.find(';', i) : std::string::npos;
    if (end != std::string::npos) {
      const unsigned long code = std::stoul(no_tags.substr(i + 3, end - i - 3), nullptr, 16);
      out += code < 0x80 ? static_cast<char>(code) : '?';
      i = end;
    } else {
      out += no_tags[i];
    }
  }
  return out;
}

void expect_svg(const fs::path& p, const std::vector<std::string>& texts) {
  ASSERT_TRUE(fs::exists(p)) << p;
  const std::string svg = read(p);
  EXPECT_TRUE(svg.starts_with("<?xml") || svg.starts_with("<svg")) << p;
  EXPECT_NE(svg.find("</svg>"), std::string::npos) << p;
  const std::string text = svg_text(svg);
  for (const std::string& t : texts) EXPECT_NE(text.find(t), std::string::npos) << "'" << t << "' not in " << p;
}

cv::Mat load_png(const fs::path& p) {
  cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
  EXPECT_FALSE(img.empty()) << p;
  return img;
}

void expect_sensible_png(const cv::Mat& img) {
  ASSERT_FALSE(img.empty());
  EXPECT_GE(img.cols, 800);
  EXPECT_GE(img.rows, 600);
  cv::Mat grey;
  cv::extractChannel(img, grey, 1);
  double lo = 0, hi = 0;
  cv::minMaxLoc(grey, &lo, &hi);
  EXPECT_LT(lo, 50);  // black text and axes on a white page
  EXPECT_GT(hi, 250);
}

// The pixels of exactly one colour within a region (cairo antialiases only the edges of a fill).
struct Blob {
  int count = 0;
  int x0 = std::numeric_limits<int>::max(), x1 = -1, y0 = std::numeric_limits<int>::max(), y1 = -1;
  double cx = 0;
  int height() const { return count ? y1 - y0 + 1 : 0; }
  int width() const { return count ? x1 - x0 + 1 : 0; }
};

Blob pixels_of(const cv::Mat& img, const cv::Vec3b& colour, cv::Rect roi = {}) {
  if (roi.area() == 0) roi = cv::Rect(0, 0, img.cols, img.rows);
  Blob b;
  for (int y = roi.y; y < roi.y + roi.height; ++y)
    for (int x = roi.x; x < roi.x + roi.width; ++x)
      if (img.at<cv::Vec3b>(y, x) == colour) {
        ++b.count, b.cx += x;
        b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x), b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
      }
  if (b.count) b.cx /= b.count;
  return b;
}

cv::Rect quadrant(const cv::Mat& img, int col, int row) {
  return {col * img.cols / 2, row * img.rows / 2, img.cols / 2, img.rows / 2};
}

// One trial's column of Fig. 10 (both its views), without the legend along the page's bottom edge.
cv::Rect fig10_column(const cv::Mat& img, int col) { return {col * img.cols / 2, 0, img.cols / 2, img.rows - 130}; }

// The bounding boxes of the connected regions of one colour (larger than a few stray pixels).
std::vector<cv::Rect> regions(const cv::Mat& img, const cv::Vec3b& colour, const cv::Rect& roi) {
  cv::Mat mask;
  cv::inRange(img(roi), colour, colour, mask);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  std::vector<cv::Rect> out;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > 20)
      out.emplace_back(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                       stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
  return out;
}

TrialRecord trial(int subject, const std::string& env, const std::string& fb, bool success, double tau, double f,
                  double t) {
  TrialRecord r;
  r.subject = subject, r.environment = env, r.feedback = fb, r.success = success;
  r.outcome = success ? "success" : "protective_stop";
  r.max_tau_k_norm = tau, r.max_f_w_norm = f, r.completion_time_s = success ? t : -1;
  return r;
}

// Three subjects, two trials each per condition; the SW torque and the subjects' spread of the hand
// force are the parameters.
std::vector<TrialRecord> study(double sw_tau, double f_spread = 1.0) {
  std::vector<TrialRecord> out;
  for (int s = 1; s <= 3; ++s)
    for (const char* env : {"soft", "hard"})
      for (const char* fb : {"W", "N"})
        for (int rep = 0; rep < 2; ++rep) {
          const bool sw = std::string(env) == "soft" && std::string(fb) == "W";
          const double tau = sw ? sw_tau : 20.0;
          out.push_back(
              trial(s, env, fb, rep == 0 || sw, tau + (rep ? 1 : -1), 12.0 + f_spread * (s - 2), 80.0 + 10 * s));
        }
  return out;
}

TEST_F(StudyFigures, Fig9WritesSvgWithPanelTitlesAndASensiblePng) {
  write_fig9(study(10.0), dir());
  expect_svg(dir_ / "fig9.svg",
             {"(a) Success rate", "(b) Arm collision torque", "(c) Hand/wrist collision force", "(d) Completion time",
              "success rate (%)", "completion time (s)", "SW", "SN", "HW", "HN"});
  const cv::Mat img = load_png(dir_ / "fig9.png");
  expect_sensible_png(img);
  for (const cv::Vec3b& c : {kSW, kSN, kHW, kHN}) EXPECT_GT(pixels_of(img, c).count, 500);
}

// Panel (b) is the top-right quadrant; its SW bar is half as tall as the HW bar when its mean is half.
TEST_F(StudyFigures, Fig9BarHeightsFollowTheMeans) {
  write_fig9(study(10.0), dir("half"));
  write_fig9(study(20.0), dir("equal"));
  const cv::Mat half = load_png(dir_ / "half" / "fig9.png"), equal = load_png(dir_ / "equal" / "fig9.png");
  ASSERT_FALSE(half.empty() || equal.empty());
  const cv::Rect b = quadrant(half, 1, 0);
  const Blob sw_half = pixels_of(half, kSW, b), hw_half = pixels_of(half, kHW, b);
  const Blob sw_equal = pixels_of(equal, kSW, b), hw_equal = pixels_of(equal, kHW, b);
  ASSERT_GT(hw_half.height(), 50);
  EXPECT_NEAR(static_cast<double>(sw_half.height()) / hw_half.height(), 0.5, 0.05);
  EXPECT_NEAR(static_cast<double>(sw_equal.height()) / hw_equal.height(), 1.0, 0.05);
  EXPECT_EQ(hw_half.height(), hw_equal.height());  // the axis did not move: HW sets its top in both
  EXPECT_LT(sw_half.cx, hw_half.cx);               // SW is left of HW
}

// Panel (c) is the bottom-left quadrant: with the same mean, the subjects' dots spread over the force
// axis when the subjects differ and sit on one line when they do not; the SD's error bar shows only then.
TEST_F(StudyFigures, Fig9DotsAndErrorBarsShowTheSubjects) {
  write_fig9(study(10.0, 1.0), dir("spread"));
  write_fig9(study(10.0, 0.0), dir("alike"));
  const cv::Mat spread = load_png(dir_ / "spread" / "fig9.png"), alike = load_png(dir_ / "alike" / "fig9.png");
  ASSERT_FALSE(spread.empty() || alike.empty());
  const cv::Vec3b dot{80, 55, 55};  // BGR
  const cv::Rect c = quadrant(spread, 0, 1);
  const Blob s = pixels_of(spread, dot, c), a = pixels_of(alike, dot, c);
  ASSERT_GT(a.count, 0);
  EXPECT_LT(a.height(), 20);  // one dot's diameter
  EXPECT_GT(s.height(), a.height() + 30);
  // Side by side across the bar, so that equal means stay visible.
  const Blob sw = pixels_of(spread, kSW, c);
  EXPECT_GT(pixels_of(spread, dot, cv::Rect(sw.x0, c.y, sw.width(), c.height)).width(), sw.width() / 2);
  // The SD's error bar rises above the bar only when the subjects differ.
  const auto dark_above_bar = [&](const cv::Mat& img) {
    const Blob bar = pixels_of(img, kSW, c);
    int dark = 0;
    for (int y = bar.y0 - 25; y < bar.y0 - 8; ++y)
      for (int x = bar.x0 + bar.width() / 2 - 2; x <= bar.x0 + bar.width() / 2 + 2; ++x)
        dark += img.at<cv::Vec3b>(y, x)[1] < 60;
    return dark;
  };
  EXPECT_GT(dark_above_bar(spread), 10);
  EXPECT_EQ(dark_above_bar(alike), 0);
}

TEST_F(StudyFigures, Fig9DrawsConditionsWithoutDataEmpty) {
  std::vector<TrialRecord> some;
  for (const TrialRecord& r : study(10.0))
    if (condition_label(r) == "SW" || condition_label(r) == "HN") some.push_back(r), some.back().success = false;
  ASSERT_NO_THROW(write_fig9(some, dir()));
  const cv::Mat img = load_png(dir_ / "fig9.png");
  expect_sensible_png(img);
  EXPECT_GT(pixels_of(img, kSW).count, 0);
  EXPECT_EQ(pixels_of(img, kSN).count, 0);
  EXPECT_EQ(pixels_of(img, kHW).count, 0);
  const cv::Rect d = quadrant(img, 1, 1);  // (d): no successful trial at all
  EXPECT_EQ(pixels_of(img, kSW, d).count + pixels_of(img, kHN, d).count, 0);
  expect_svg(dir_ / "fig9.svg", {"no data", "n = 0"});
  ASSERT_NO_THROW(write_fig9({}, dir("none")));
  expect_sensible_png(load_png(dir_ / "none" / "fig9.png"));
}

TEST_F(StudyFigures, Fig9UnwritableFolderThrowsWithThePath) {
  const fs::path not_a_dir = dir_ / "plain_file";
  std::ofstream(not_a_dir) << "x";
  try {
    write_fig9(study(10.0), not_a_dir.string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((not_a_dir / "fig9.svg").string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_fig9(study(10.0), (dir_ / "missing" / "deeper").string()), std::runtime_error);
}

Fig10Trial fig10_trial(const std::string& title, double contact_x) {
  Fig10Trial t;
  t.title = title;
  for (int i = 0; i <= 50; ++i) t.path_B.push_back({0.2 + 0.01 * i, -0.3 + 0.008 * i, 0.3 - 0.002 * i});
  t.contacts = {{{contact_x, 0.0, 0.25}, 1}, {{0.45, -0.1, 0.28}, 2}};
  return t;
}

std::vector<FigObstacle> fig10_obstacles(bool soft) {
  return {{"ball", "sphere", {0.08, 0, 0}, {0.55, 0.2, 0.05}, 0, soft},
          {"wall", "box", {0.05, 0.3, 0.2}, {0.35, 0.05, 0.1}, 0.4, !soft},
          {"post", "cylinder", {0.03, 0.3, 0}, {0.6, -0.2, 0.15}, 0, !soft}};
}

TEST_F(StudyFigures, Fig10WritesBothViewsWithObstaclesAndContacts) {
  write_fig10(fig10_trial("Soft trial #1", 0.4), fig10_trial("Hard trial", 0.4), fig10_obstacles(true),
              fig10_obstacles(false), dir());
  expect_svg(dir_ / "fig10.svg", {"(a) Soft trial #1", "(b) Hard trial", "top view", "side view", "x (m)", "y (m)",
                                  "z (m)", "forearm armband", "upper-arm armband"});
  const cv::Mat img = load_png(dir_ / "fig10.png");
  expect_sensible_png(img);
  for (int col = 0; col < 2; ++col) {  // each colour in both views of both trials
    const cv::Rect r = fig10_column(img, col);
    EXPECT_EQ(regions(img, kHandContact, r).size(), 2u) << "column " << col;
    EXPECT_EQ(regions(img, kArmContact, r).size(), 2u) << "column " << col;
    EXPECT_GE(regions(img, kSoftFill, r).size(), 2u) << "column " << col;
    EXPECT_GE(regions(img, kHardFill, r).size(), 2u) << "column " << col;
  }
}

// The soft ball is the only obstacle: at equal axis scale it is a circle of the same size in the top
// and the side view; and the hand contact moves right with its x.
TEST_F(StudyFigures, Fig10HasEqualAxisScaleAndPlacesContactsByPosition) {
  std::vector<FigObstacle> soft = {fig10_obstacles(true)[0]}, hard = {};
  write_fig10(fig10_trial("S", 0.3), fig10_trial("H", 0.3), soft, hard, dir("left"));
  write_fig10(fig10_trial("S", 0.6), fig10_trial("H", 0.6), soft, hard, dir("right"));
  const cv::Mat left = load_png(dir_ / "left" / "fig10.png"), right = load_png(dir_ / "right" / "fig10.png");
  ASSERT_FALSE(left.empty() || right.empty());
  const cv::Rect a = fig10_column(left, 0);
  const std::vector<cv::Rect> balls = regions(left, kSoftFill, a);
  ASSERT_EQ(balls.size(), 2u);
  for (const cv::Rect& b : balls) {
    EXPECT_GT(b.width, 40);
    EXPECT_NEAR(b.width, b.height, 3);
    EXPECT_NEAR(b.width, balls[0].width, 2);
  }
  EXPECT_NEAR(balls[0].x, balls[1].x, 2);  // the views share the x axis
  EXPECT_TRUE(regions(left, kSoftFill, fig10_column(left, 1)).empty());
  EXPECT_GT(pixels_of(right, kHandContact, a).cx, pixels_of(left, kHandContact, a).cx + 50);
}

TEST_F(StudyFigures, Fig10EmptyTrialsDoNotCrashAndBadFoldersThrow) {
  ASSERT_NO_THROW(write_fig10({}, {}, {}, {}, dir()));
  expect_sensible_png(load_png(dir_ / "fig10.png"));
  const std::string missing = (dir_ / "missing").string();
  try {
    write_fig10({}, {}, {}, {}, missing);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  FigObstacle cone{"cone", "cone", {0.1, 0.1, 0.1}, {}, 0, true};
  EXPECT_THROW(write_fig10({}, {}, {cone}, {}, dir()), std::runtime_error);
}

// PLplot's global state: many figures in one process, each output the same as the first.
TEST_F(StudyFigures, RepeatedCallsGiveTheSameFigures) {
  write_fig9(study(10.0), dir("first"));
  for (int i = 0; i < 3; ++i) write_fig9(study(10.0), dir("again"));
  write_fig10(fig10_trial("S", 0.3), fig10_trial("H", 0.3), fig10_obstacles(true), fig10_obstacles(false), dir());
  EXPECT_EQ(read(dir_ / "first" / "fig9.svg"), read(dir_ / "again" / "fig9.svg"));
  const cv::Mat a = load_png(dir_ / "first" / "fig9.png"), b = load_png(dir_ / "again" / "fig9.png");
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
}

}  // namespace
}  // namespace haptel::study
