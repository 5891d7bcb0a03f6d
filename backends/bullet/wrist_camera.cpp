// Offscreen rendering: EGL (device platform, then surfaceless, then the default display), an OpenGL
// context without any surface, a framebuffer object with colour and depth, and the fixed-function
// pipeline (flat shapes, one light) — enough for a recognisable wrist view and cheap on llvmpipe.
#define GL_GLEXT_PROTOTYPES 1
#include "wrist_camera.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <thread>
#include <vector>

#include "haptel/sdk/output_file.hpp"

namespace haptel::bullet {

namespace {

// A symbolic link or a FIFO where an output file goes is refused, as for every file of a run (a link
// would be followed by the writer, a FIFO would block it). open_output_file creates the file safely or
// throws; the writer then replaces or reopens that regular file.
void refuse_unsafe_output(const std::string& path) {
  try {
    std::fclose(sdk::open_output_file(path));
  } catch (const sdk::OutputFileError& e) {
    throw CameraError(e.what());
  }
}

constexpr double kPi = 3.14159265358979323846;

// Triangles with normals, drawn from client arrays.
struct Mesh {
  std::vector<float> v, n;
  void tri(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c, const Eigen::Vector3f& na,
           const Eigen::Vector3f& nb, const Eigen::Vector3f& nc) {
    for (const auto* p : {&a, &b, &c}) v.insert(v.end(), {p->x(), p->y(), p->z()});
    for (const auto* p : {&na, &nb, &nc}) n.insert(n.end(), {p->x(), p->y(), p->z()});
  }
  void quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c, const Eigen::Vector3f& d,
            const Eigen::Vector3f& normal) {
    tri(a, b, c, normal, normal, normal);
    tri(a, c, d, normal, normal, normal);
  }
  void draw() const {
    glVertexPointer(3, GL_FLOAT, 0, v.data());
    glNormalPointer(GL_FLOAT, 0, n.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(v.size() / 3));
  }
};

// Unit cube [-0.5, 0.5]³.
Mesh make_box() {
  Mesh m;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = -1; side <= 1; side += 2) {
      Eigen::Vector3f nrm = Eigen::Vector3f::Zero();
      nrm[axis] = static_cast<float>(side);
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      Eigen::Vector3f c[4];
      const float su[4] = {-0.5f, 0.5f, 0.5f, -0.5f}, sw[4] = {-0.5f, -0.5f, 0.5f, 0.5f};
      for (int k = 0; k < 4; ++k) {
        c[k] = Eigen::Vector3f::Zero();
        c[k][axis] = 0.5f * static_cast<float>(side);
        c[k][u] = su[k];
        c[k][w] = sw[k] * static_cast<float>(side);
      }
      m.quad(c[0], c[1], c[2], c[3], nrm);
    }
  }
  return m;
}

// Unit cylinder: radius 1, z from -0.5 to 0.5.
Mesh make_cylinder(int segments) {
  Mesh m;
  for (int i = 0; i < segments; ++i) {
    const float a0 = static_cast<float>(2 * kPi * i / segments), a1 = static_cast<float>(2 * kPi * (i + 1) / segments);
    const Eigen::Vector3f r0(std::cos(a0), std::sin(a0), 0), r1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3f up(0, 0, 0.5f), z(0, 0, 1);
    m.tri(r0 - up, r1 - up, r1 + up, r0, r1, r1);
    m.tri(r0 - up, r1 + up, r0 + up, r0, r1, r0);
    m.tri(up, r0 + up, r1 + up, z, z, z);
    m.tri(-up, r1 - up, r0 - up, -z, -z, -z);
  }
  return m;
}

// Unit sphere.
Mesh make_sphere(int stacks, int slices) {
  Mesh m;
  auto p = [&](int i, int j) {
    const double th = kPi * i / stacks, ph = 2 * kPi * j / slices;
    return Eigen::Vector3f(static_cast<float>(std::sin(th) * std::cos(ph)),
                           static_cast<float>(std::sin(th) * std::sin(ph)), static_cast<float>(std::cos(th)));
  };
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const auto a = p(i, j), b = p(i + 1, j), c = p(i + 1, j + 1), d = p(i, j + 1);
      m.tri(a, b, c, a, b, c);
      m.tri(a, c, d, a, c, d);
    }
  }
  return m;
}

std::string egl_error(const char* what) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s failed (EGL error 0x%04x)", what, static_cast<unsigned>(eglGetError()));
  return buf;
}

}  // namespace

// An EGL context with its framebuffer. Creating one costs the shader compilation of the first frame
// (tens of ms on llvmpipe), so finished cameras hand theirs back to a per-process pool and the next
// camera (the next trial in a benchmark, another episode) reuses it.
struct GlContext {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLuint fbo = 0, colour = 0, depth = 0;
  int width = 0, height = 0;

  void open_display() {
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLint major = 0, minor = 0;
    // 1. A device (a GPU, or Mesa's software device).
    if (get_platform_display && query_devices) {
      EGLDeviceEXT devices[8];
      EGLint n = 0;
      if (query_devices(8, devices, &n) && n > 0) {
        for (EGLint i = 0; i < n && display == EGL_NO_DISPLAY; ++i) {
          EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
          if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) display = d;
        }
      }
    }
    // 2. Mesa's surfaceless platform.
    if (display == EGL_NO_DISPLAY && get_platform_display) {
      EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) display = d;
    }
    // 3. Whatever the default is.
    if (display == EGL_NO_DISPLAY) {
      EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
      if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) display = d;
    }
    if (display == EGL_NO_DISPLAY)
      throw CameraError("no EGL display (install libegl-mesa0 and libgl1-mesa-dri for software rendering)");
  }

  void create_context() {
    if (!eglBindAPI(EGL_OPENGL_API)) throw CameraError(egl_error("eglBindAPI(OpenGL)"));
    // A context without a config or surface (EGL_KHR_no_config_context, _surfaceless_context): we draw
    // into our own framebuffer object.
    context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT) {
      const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLConfig config;
      EGLint n = 0;
      if (eglChooseConfig(display, attribs, &config, 1, &n) && n > 0)
        context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    }
    if (context == EGL_NO_CONTEXT) throw CameraError(egl_error("eglCreateContext"));
  }

  void make_current() {
    if (eglGetCurrentContext() == context) return;
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
      throw CameraError(egl_error("eglMakeCurrent"));
  }
  // Lets another thread make it current.
  void release() { eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

  void size_framebuffer(int w, int h) {
    make_current();
    if (fbo != 0 && w == width && h == height) return;
    delete_framebuffer();
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(1, &colour);
    glBindRenderbuffer(GL_RENDERBUFFER, colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw CameraError("the offscreen framebuffer is incomplete");
    width = w;
    height = h;
  }

  void delete_framebuffer() {
    if (depth) glDeleteRenderbuffers(1, &depth);
    if (colour) glDeleteRenderbuffers(1, &colour);
    if (fbo) glDeleteFramebuffers(1, &fbo);
    depth = colour = fbo = 0;
  }
};

class ContextPool {
 public:
  static ContextPool& instance() {
    static ContextPool pool;  // lives until exit: contexts are cheap to keep, costly to rebuild
    return pool;
  }
  std::unique_ptr<GlContext> take() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        auto c = std::move(free_.back());
        free_.pop_back();
        return c;
      }
    }
    auto c = std::make_unique<GlContext>();
    c->open_display();
    c->create_context();
    return c;
  }
  void give_back(std::unique_ptr<GlContext> c) {
    c->release();
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(c));
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<GlContext>> free_;
};

struct WristCamera::Gl {
  std::unique_ptr<GlContext> ctx;
  Mesh box, cylinder, sphere;
  cv::VideoWriter video;
  cv::Mat frame_bgr;

  // Video encoding runs on its own thread (the machine has a second core, the step loop does not
  // wait for the encoder): a small ring of preallocated frames between the two.
  static constexpr int kRing = 4;
  cv::Mat ring[kRing];
  int head = 0, count = 0;  // next slot to write, frames queued
  bool closing = false;
  std::mutex mutex;
  std::condition_variable cv_filled, cv_freed;
  std::thread encoder;

  void start_encoder(int w, int h) {
    for (auto& m : ring) m = cv::Mat(h, w, CV_8UC3);
    encoder = std::thread([this] {
      for (;;) {
        std::unique_lock<std::mutex> lock(mutex);
        cv_filled.wait(lock, [this] { return count > 0 || closing; });
        if (count == 0 && closing) return;
        const int slot = (head - count + kRing) % kRing;
        lock.unlock();
        video.write(ring[slot]);  // the slot is not reused until count drops
        lock.lock();
        --count;
        cv_freed.notify_one();
      }
    });
  }
  void enqueue(const cv::Mat& frame) {
    std::unique_lock<std::mutex> lock(mutex);
    cv_freed.wait(lock, [this] { return count < kRing; });  // never drop a frame
    frame.copyTo(ring[head]);
    head = (head + 1) % kRing;
    ++count;
    cv_filled.notify_one();
  }
  void stop_encoder() {
    if (!encoder.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      closing = true;
    }
    cv_filled.notify_one();
    encoder.join();
  }

  ~Gl() {
    stop_encoder();
    if (ctx) ContextPool::instance().give_back(std::move(ctx));
  }
};

WristCamera::WristCamera(const CameraSettings& settings) : settings_(settings), gl_(std::make_unique<Gl>()) {
  gl_->ctx = ContextPool::instance().take();
  gl_->ctx->size_framebuffer(settings_.width, settings_.height);
  gl_->box = make_box();
  gl_->cylinder = make_cylinder(24);
  gl_->sphere = make_sphere(12, 24);
  rgb_.assign(static_cast<std::size_t>(settings_.width) * static_cast<std::size_t>(settings_.height) * 3, 0);
  gl_->frame_bgr = cv::Mat(settings_.height, settings_.width, CV_8UC3);
  if (!settings_.video_path.empty()) {
    const std::string ext = std::filesystem::path(settings_.video_path).extension().string();
    const int fourcc =
        ext == ".mp4" ? cv::VideoWriter::fourcc('m', 'p', '4', 'v') : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    refuse_unsafe_output(settings_.video_path);
    if (!gl_->video.open(settings_.video_path, cv::CAP_FFMPEG, fourcc, settings_.fps,
                         cv::Size(settings_.width, settings_.height)))
      throw CameraError("cannot open the video file " + settings_.video_path);
    gl_->start_encoder(settings_.width, settings_.height);
  }
}

WristCamera::~WristCamera() {
  try {
    finish();
  } catch (...) {
  }
}

void WristCamera::render(std::span<const Drawable> scene, const Eigen::Isometry3d& T_B_C) {
  const auto t0 = std::chrono::steady_clock::now();
  gl_->ctx->make_current();
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->ctx->fbo);
  glViewport(0, 0, settings_.width, settings_.height);
  glClearColor(0.78f, 0.82f, 0.86f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_NORMALIZE);  // shapes are scaled

  // Projection: a pinhole with the vertical field of view.
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double aspect = static_cast<double>(settings_.width) / settings_.height;
  const double top = settings_.near_m * std::tan(0.5 * settings_.fov_y_deg * kPi / 180.0);
  glFrustum(-top * aspect, top * aspect, -top, top, settings_.near_m, settings_.far_m);

  // View: GL's camera looks down its −z with y up; C looks down +z with y down.
  Eigen::Isometry3d T_C_GL = Eigen::Isometry3d::Identity();
  T_C_GL.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Matrix4d view = (T_B_C * T_C_GL).inverse().matrix();
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view.data());

  // One light from above and behind the camera, plus ambient, set in B.
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  const GLfloat light_dir[4] = {0.3f, -0.2f, 1.0f, 0.0f};
  const GLfloat diffuse[4] = {0.7f, 0.7f, 0.7f, 1.0f}, ambient[4] = {0.35f, 0.35f, 0.35f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);

  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  for (const Drawable& d : scene) {
    glPushMatrix();
    glMultMatrixd(d.T_B_G.matrix().data());
    glColor3f(d.colour[0], d.colour[1], d.colour[2]);
    switch (d.kind) {
      case CollisionPrimitive::Box:
        glScaled(d.size.x(), d.size.y(), d.size.z());
        gl_->box.draw();
        break;
      case CollisionPrimitive::Cylinder:
        glScaled(d.size.x(), d.size.x(), d.size.y());
        gl_->cylinder.draw();
        break;
      case CollisionPrimitive::Sphere:
        glScaled(d.size.x(), d.size.x(), d.size.x());
        gl_->sphere.draw();
        break;
    }
    glPopMatrix();
  }
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);

  // Read back, flipping GL's bottom-up rows.
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  cv::Mat& bgr = gl_->frame_bgr;
  glReadPixels(0, 0, settings_.width, settings_.height, GL_BGR, GL_UNSIGNED_BYTE, bgr.data);
  cv::flip(bgr, bgr, 0);
  const auto t1 = std::chrono::steady_clock::now();
  for (int y = 0; y < settings_.height; ++y) {
    const uint8_t* src = bgr.ptr<uint8_t>(y);
    uint8_t* dst = &rgb_[static_cast<std::size_t>(y) * static_cast<std::size_t>(settings_.width) * 3];
    for (int x = 0; x < settings_.width; ++x) {
      dst[3 * x] = src[3 * x + 2];
      dst[3 * x + 1] = src[3 * x + 1];
      dst[3 * x + 2] = src[3 * x];
    }
  }
  if (gl_->video.isOpened()) gl_->enqueue(bgr);
  ++frames_;
  const auto t2 = std::chrono::steady_clock::now();
  render_s_ += std::chrono::duration<double>(t1 - t0).count();
  encode_s_ += std::chrono::duration<double>(t2 - t1).count();
}

void WristCamera::finish() {
  if (finished_) return;
  finished_ = true;
  gl_->stop_encoder();
  if (gl_->video.isOpened()) gl_->video.release();
  if (settings_.png_path.empty() || frames_ == 0) return;
  // Encoded here and written by the SDK's safe writer, never by imwrite, which follows a symbolic link
  // planted at the path and overwrites what it points to.
  std::vector<uchar> png;
  if (!cv::imencode(".png", gl_->frame_bgr, png)) throw CameraError("cannot encode " + settings_.png_path);
  try {
    sdk::check_output_path(settings_.png_path);  // a link planted since configure: refused, the file kept
    sdk::write_file_atomically(settings_.png_path, std::string(png.begin(), png.end()));
  } catch (const sdk::OutputFileError& e) {
    throw CameraError(e.what());
  }
}

}  // namespace haptel::bullet
