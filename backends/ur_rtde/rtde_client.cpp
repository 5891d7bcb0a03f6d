#include "rtde_client.hpp"

#include <sys/socket.h>

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "big_endian.hpp"
#include "haptel/abi.h"

namespace haptel::ur_rtde {

namespace {
int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }
std::string reg(const char* prefix, int n) { return std::string(prefix) + std::to_string(n); }
}  // namespace

std::vector<std::string> RtdeClient::output_names(int b) {
  return {"timestamp",
          "actual_q",
          "actual_qd",
          "actual_current",
          "robot_mode",
          "safety_mode",
          "runtime_state",
          reg("output_int_register_", b),
          reg("output_int_register_", b + 1),
          reg("output_int_register_", b + 2)};
}
std::vector<std::string> RtdeClient::output_types() {
  return {"DOUBLE", "VECTOR6D", "VECTOR6D", "VECTOR6D", "INT32", "INT32", "UINT32", "INT32", "INT32", "INT32"};
}
std::vector<std::string> RtdeClient::input_names(int b) {
  std::vector<std::string> n = {reg("input_int_register_", b), reg("input_int_register_", b + 1),
                                reg("input_int_register_", b + 2)};
  for (int i = 0; i < 6; ++i) n.push_back(reg("input_double_register_", b + i));
  return n;
}
std::vector<std::string> RtdeClient::input_types() {
  return {"INT32", "INT32", "INT32", "DOUBLE", "DOUBLE", "DOUBLE", "DOUBLE", "DOUBLE", "DOUBLE"};
}

RtdeClient::RtdeClient(RtdeClientConfig config, Log log) : config_(std::move(config)), log_(std::move(log)) {}

RtdeClient::~RtdeClient() { close(); }

void RtdeClient::set_error(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(error_, sizeof error_, fmt, ap);
  va_end(ap);
}

void RtdeClient::send_setup(const std::vector<uint8_t>& package) {
  const int e = net::send_all(fd_.get(), package.data(), package.size(), to_ns(config_.reply_timeout_s));
  if (e != 0)
    throw net::NetError("RTDE " + config_.host + ":" + std::to_string(config_.port) +
                        ": send failed: " + std::strerror(e));
}

std::vector<uint8_t> RtdeClient::request(const std::vector<uint8_t>& package, uint8_t reply_type) {
  send_setup(package);
  const int64_t deadline = net::monotonic_ns() + to_ns(config_.reply_timeout_s);
  const std::string where = "RTDE " + config_.host + ":" + std::to_string(config_.port);
  for (;;) {
    rtde::FrameBuffer::Frame f;
    for (;;) {
      const auto n = rx_.next(&f);
      if (n == rtde::FrameBuffer::Next::kNone) break;
      if (n == rtde::FrameBuffer::Next::kBadHeader)
        throw rtde::ProtocolError(where + ": package size field < 3, stream out of step");
      if (f.type == reply_type) {
        std::vector<uint8_t> payload(f.payload.begin(), f.payload.end());
        rx_.compact();
        return payload;
      }
      if (f.type == rtde::kTextMessage) log_text(f.payload);
      // Anything else (a data package of an earlier START) is not the reply: skip it.
    }
    rx_.compact();
    const int64_t left = deadline - net::monotonic_ns();
    const int w = left > 0 ? net::wait_readable(fd_.get(), left) : 0;
    if (w == 0)
      throw net::NetError(where + ": no reply of type '" + std::string(1, static_cast<char>(reply_type)) + "' within " +
                          std::to_string(config_.reply_timeout_s) + " s");
    if (w < 0) throw net::NetError(where + ": " + std::strerror(-w));
    if (drain() < 0) throw net::NetError(where + ": " + error_);
  }
}

void RtdeClient::connect() {
  fd_ = net::tcp_connect(config_.host, config_.port, config_.connect_timeout_s);
  broken_ = false;
  rx_.clear();
  const std::string where = "RTDE " + config_.host + ":" + std::to_string(config_.port);

  // 1. Protocol version: ask for the highest, fall back to 1 (URCL RTDEClient::setupCommunication).
  protocol_ = 0;
  for (int v = config_.protocol; v >= 1; --v) {
    if (rtde::parse_accepted(
            request(rtde::request_protocol_version(static_cast<uint16_t>(v)), rtde::kRequestProtocolVersion))) {
      protocol_ = v;
      break;
    }
    log_(HAPTEL_LOG_WARN, where + ": controller refused RTDE protocol version " + std::to_string(v));
  }
  if (protocol_ == 0)
    throw rtde::ProtocolError(where + ": controller refused RTDE protocol versions 1.." +
                              std::to_string(config_.protocol));

  // 2. Controller version: CB3 or e-Series (maximum rate), and which registers exist.
  version_ = rtde::parse_controller_version(request(rtde::get_urcontrol_version(), rtde::kGetUrcontrolVersion));
  const double max_f = version_.max_frequency_hz();
  if (protocol_ >= 2) {
    frequency_hz_ = config_.frequency_hz == 0 ? max_f : config_.frequency_hz;
    if (!(frequency_hz_ > 0 && frequency_hz_ <= max_f))
      throw RtdeConfigError("frequency_hz " + std::to_string(config_.frequency_hz) + ": the controller (" +
                            version_.text() + ") streams at most " + std::to_string(max_f) + " Hz");
  } else {
    frequency_hz_ = max_f;  // v1 cannot choose: data comes at the maximum
    if (config_.frequency_hz != 0 && config_.frequency_hz != max_f)
      log_(HAPTEL_LOG_WARN,
           where + ": RTDE v1 cannot set a frequency; using the controller's " + std::to_string(max_f) + " Hz");
  }
  if (config_.register_base < 0) {
    register_base_ = version_.has_upper_registers() ? 24 : 0;
  } else {
    register_base_ = config_.register_base;
  }
  if (register_base_ < 0 || register_base_ + 5 > 47)
    throw RtdeConfigError("register_base " + std::to_string(register_base_) +
                          ": needs registers base..base+5 within 0..47");

  // 3. Output recipe.
  const auto out_names = output_names(register_base_);
  const auto out_reply = rtde::parse_setup_reply(
      request(rtde::setup_outputs(protocol_, frequency_hz_, out_names), rtde::kSetupOutputs), protocol_ >= 2);
  try {
    outputs_ = rtde::Recipe(out_names, out_reply.types, output_types());
  } catch (const rtde::RecipeError& e) {
    // Registers from 24 exist from PolyScope 3.9 / 5.3 on: say so when it is one of them the controller lacks.
    const bool upper_register = e.kind == rtde::RecipeError::Kind::NotFound && register_base_ >= 24 &&
                                e.field.find("_register_") != std::string::npos;
    throw RtdeConfigError(
        where + " output recipe: " + e.what() +
        (upper_register ? " (registers 24..47 need PolyScope >= 3.9 / 5.3; try register_base: 0)" : ""));
  } catch (const rtde::ProtocolError& e) {
    throw rtde::ProtocolError(where + " output recipe: " + e.what());
  }
  output_id_ = out_reply.recipe_id;

  // 4. Input recipe: the control script's registers.
  const auto in_names = input_names(register_base_);
  const auto in_reply = rtde::parse_setup_reply(request(rtde::setup_inputs(in_names), rtde::kSetupInputs), true);
  try {
    (void)rtde::Recipe(in_names, in_reply.types, input_types());
  } catch (const rtde::RecipeError& e) {
    throw RtdeConfigError(where + " input recipe: " + e.what());
  } catch (const rtde::ProtocolError& e) {
    throw rtde::ProtocolError(where + " input recipe: " + e.what());
  }
  input_id_ = in_reply.recipe_id;

  // 5. Start the stream.
  if (!rtde::parse_accepted(request(rtde::start(), rtde::kStart)))
    throw rtde::ProtocolError(where + ": controller refused to START the RTDE stream");
  log_(HAPTEL_LOG_INFO, where + ": controller " + version_.text() + (version_.e_series() ? " (e-Series)" : " (CB3)") +
                            ", RTDE v" + std::to_string(protocol_) + ", " + std::to_string(frequency_hz_) +
                            " Hz, registers from " + std::to_string(register_base_));
}

int RtdeClient::drain() {
  for (;;) {
    if (rx_.write_space() < 4096) rx_.compact();
    if (rx_.write_space() < 4096) return 1;  // full of complete packages: parse them, then read on
    const ssize_t k = ::recv(fd_.get(), rx_.write_ptr(), rx_.write_space(), MSG_DONTWAIT);
    if (k > 0) {
      rx_.commit(static_cast<std::size_t>(k));
      continue;
    }
    if (k == 0) {
      set_error("the controller closed the RTDE connection");
      broken_ = true;
      return -1;
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    set_error("RTDE receive: %s", std::strerror(errno));
    broken_ = true;
    return -1;
  }
}

bool RtdeClient::decode(const rtde::FrameBuffer::Frame& f, RtdeState& out) {
  std::size_t at = 0;
  if (protocol_ >= 2) {  // v2 output data starts with the recipe id; v1 has none
    if (f.payload.empty() || f.payload[0] != output_id_) {
      set_error("RTDE data package for recipe %d, expected %d", f.payload.empty() ? -1 : f.payload[0], output_id_);
      return false;
    }
    at = 1;
  }
  if (f.payload.size() != at + outputs_.field_bytes()) {
    set_error("RTDE data package of %zu bytes, the output recipe needs %zu", f.payload.size() + rtde::kHeaderSize,
              at + outputs_.field_bytes() + rtde::kHeaderSize);
    return false;
  }
  const uint8_t* p = f.payload.data() + at;
  const auto& fl = outputs_.fields();  // in output_names() order
  out.timestamp_s = be::get_f64(p + fl[0].offset);
  for (int i = 0; i < 6; ++i) {
    out.q[i] = be::get_f64(p + fl[1].offset + 8 * static_cast<std::size_t>(i));
    out.qd[i] = be::get_f64(p + fl[2].offset + 8 * static_cast<std::size_t>(i));
    out.current_A[i] = be::get_f64(p + fl[3].offset + 8 * static_cast<std::size_t>(i));
  }
  out.robot_mode = be::get_i32(p + fl[4].offset);
  out.safety_mode = be::get_i32(p + fl[5].offset);
  out.runtime_state = be::get_u32(p + fl[6].offset);
  out.program_state = be::get_i32(p + fl[7].offset);
  out.applied_seq = be::get_i32(p + fl[8].offset);
  out.program_session = be::get_i32(p + fl[9].offset);
  return true;
}

void RtdeClient::log_text(std::span<const uint8_t> payload) {
  try {
    const auto m = rtde::parse_text_message(payload, protocol_);
    const int level = m.level <= 1 ? HAPTEL_LOG_ERROR : m.level == 2 ? HAPTEL_LOG_WARN : HAPTEL_LOG_INFO;
    log_(level, std::string("controller ") + rtde::level_name(m.level) + (m.source.empty() ? "" : " from " + m.source) +
                    ": " + m.message);
  } catch (const std::exception& e) {
    log_(HAPTEL_LOG_WARN, std::string("unreadable RTDE text message: ") + e.what());
  }
}

RtdeClient::Result RtdeClient::read(RtdeState& out, int64_t timeout_ns) {
  if (!connected()) {
    if (error_[0] == '\0') set_error("RTDE is not connected");
    return Result::kClosed;
  }
  const int64_t deadline = net::monotonic_ns() + timeout_ns;
  for (;;) {
    bool got = false;
    int more = 1;
    while (more == 1) {  // read what the socket holds, parsing as we go so a long backlog never overflows
      more = drain();
      if (more < 0) return Result::kClosed;
      rtde::FrameBuffer::Frame f;
      for (;;) {
        const auto n = rx_.next(&f);
        if (n == rtde::FrameBuffer::Next::kNone) break;
        if (n == rtde::FrameBuffer::Next::kBadHeader) {
          set_error("RTDE package size field < 3: the stream is out of step");
          broken_ = true;
          return Result::kError;
        }
        if (f.type == rtde::kDataPackage) {
          if (!decode(f, out)) {
            broken_ = true;
            return Result::kError;
          }
          if (got) ++skipped_;  // a newer package superseded this one before anyone read it
          got = true;
        } else if (f.type == rtde::kTextMessage) {
          log_text(f.payload);
        }
        // Other types (a late reply) carry nothing for the cycle.
      }
      rx_.compact();
    }
    if (got) {
      out.rx_ns = net::monotonic_ns();
      return Result::kOk;
    }
    const int64_t left = deadline - net::monotonic_ns();
    const int w = left > 0 ? net::wait_readable(fd_.get(), left) : 0;
    if (w == 0) {
      set_error("no RTDE data package for %.0f ms (the robot sends one every %.1f ms)",
                static_cast<double>(timeout_ns) * 1e-6, 1e3 / frequency_hz_);
      return Result::kTimeout;
    }
    if (w < 0) {
      set_error("RTDE wait: %s", std::strerror(-w));
      broken_ = true;
      return Result::kError;
    }
  }
}

int RtdeClient::send(const RtdeInputs& in) {
  std::lock_guard<std::mutex> lock(send_mutex_);
  if (!connected()) {
    set_error("RTDE is not connected");
    return ENOTCONN;
  }
  uint8_t b[kInputPackageSize];
  be::put_u16(b, static_cast<uint16_t>(kInputPackageSize));
  b[2] = rtde::kDataPackage;
  b[3] = input_id_;  // input data packages carry their recipe id in every protocol version
  be::put_i32(b + 4, in.seq);
  be::put_i32(b + 8, in.mode);
  be::put_i32(b + 12, in.session);
  for (int i = 0; i < 6; ++i) be::put_f64(b + 16 + 8 * i, in.qd[i]);
  const int e = net::send_all(fd_.get(), b, sizeof b, to_ns(config_.send_timeout_s));
  if (e != 0) {
    set_error("RTDE send: %s", std::strerror(e));
    if (e != ETIMEDOUT) broken_ = true;
  }
  return e;
}

void RtdeClient::close() {
  if (!fd_.valid()) return;
  if (!broken_) {
    const auto p = rtde::pause();
    (void)net::send_all(fd_.get(), p.data(), p.size(), 10'000'000);
  }
  fd_.reset();
}

}  // namespace haptel::ur_rtde
