#include "rtde_protocol.hpp"

#include <cstring>

#include "big_endian.hpp"

namespace haptel::ur_rtde::rtde {

std::size_t type_size(std::string_view t) {
  // serialize.py DataConfig.unpack_recipe: struct codes ? B I Q i d, vectors of 3 or 6 of them.
  if (t == "BOOL" || t == "UINT8") return 1;
  if (t == "UINT32" || t == "INT32") return 4;
  if (t == "UINT64" || t == "DOUBLE") return 8;
  if (t == "VECTOR3D") return 24;
  if (t == "VECTOR6D") return 48;
  if (t == "VECTOR6INT32" || t == "VECTOR6UINT32") return 24;
  return 0;
}

std::vector<uint8_t> package(uint8_t type, std::span<const uint8_t> payload) {
  if (payload.size() + kHeaderSize > kMaxPackageSize) throw ProtocolError("RTDE package too large");
  std::vector<uint8_t> out(kHeaderSize + payload.size());
  be::put_u16(out.data(), static_cast<uint16_t>(out.size()));  // the size counts the header itself
  out[2] = type;
  if (!payload.empty()) std::memcpy(out.data() + kHeaderSize, payload.data(), payload.size());
  return out;
}

std::vector<uint8_t> request_protocol_version(uint16_t version) {
  uint8_t p[2];
  be::put_u16(p, version);
  return package(kRequestProtocolVersion, p);
}

std::vector<uint8_t> get_urcontrol_version() { return package(kGetUrcontrolVersion, {}); }

namespace {
std::string join_names(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) {
    if (!list.empty()) list += ',';
    list += n;
  }
  if (list.size() > kMaxNameListBytes)
    throw ProtocolError("RTDE setup name list is " + std::to_string(list.size()) +
                        " bytes, the controller accepts at most 2048");
  return list;
}
}  // namespace

std::vector<uint8_t> setup_outputs(int protocol, double frequency_hz, const std::vector<std::string>& names) {
  const std::string list = join_names(names);
  std::vector<uint8_t> payload;
  if (protocol >= 2) {
    payload.resize(8);
    be::put_f64(payload.data(), frequency_hz);
  }
  payload.insert(payload.end(), list.begin(), list.end());
  return package(kSetupOutputs, payload);
}

std::vector<uint8_t> setup_inputs(const std::vector<std::string>& names) {
  const std::string list = join_names(names);
  return package(kSetupInputs, std::span(reinterpret_cast<const uint8_t*>(list.data()), list.size()));
}

std::vector<uint8_t> start() { return package(kStart, {}); }
std::vector<uint8_t> pause() { return package(kPause, {}); }

std::string ControllerVersion::text() const {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix) + "." +
         std::to_string(build);
}

bool parse_accepted(std::span<const uint8_t> payload) {
  if (payload.size() != 1)
    throw ProtocolError("expected a 1-byte accepted flag, got " + std::to_string(payload.size()) + " bytes");
  return payload[0] != 0;
}

ControllerVersion parse_controller_version(std::span<const uint8_t> p) {
  if (p.size() != 16)
    throw ProtocolError("controller version reply has " + std::to_string(p.size()) + " bytes, expected 16");
  return {be::get_u32(p.data()), be::get_u32(p.data() + 4), be::get_u32(p.data() + 8), be::get_u32(p.data() + 12)};
}

SetupReply parse_setup_reply(std::span<const uint8_t> p, bool has_recipe_id) {
  SetupReply r;
  std::size_t at = 0;
  if (has_recipe_id) {
    if (p.empty()) throw ProtocolError("setup reply without a recipe id");
    r.recipe_id = p[0];
    at = 1;
  }
  std::string item;
  for (std::size_t i = at; i <= p.size(); ++i) {
    if (i == p.size() || p[i] == ',') {
      r.types.push_back(item);
      item.clear();
    } else {
      item += static_cast<char>(p[i]);
    }
  }
  return r;
}

TextMessage parse_text_message(std::span<const uint8_t> p, int protocol) {
  TextMessage m;
  if (protocol < 2) {  // v1: uint8 level, then the message to the end
    if (p.empty()) throw ProtocolError("empty v1 text message");
    m.level = p[0];
    m.message.assign(reinterpret_cast<const char*>(p.data() + 1), p.size() - 1);
    return m;
  }
  // v2: uint8 length, message, uint8 length, source, uint8 level
  std::size_t at = 0;
  auto take = [&](std::string& out) {
    if (at >= p.size()) throw ProtocolError("truncated v2 text message");
    const std::size_t n = p[at++];
    if (at + n > p.size()) throw ProtocolError("truncated v2 text message");
    out.assign(reinterpret_cast<const char*>(p.data() + at), n);
    at += n;
  };
  take(m.message);
  take(m.source);
  if (at + 1 != p.size())
    throw ProtocolError("v2 text message has " + std::to_string(p.size() - at) +
                        " bytes after the source, expected 1 (level)");
  m.level = p[at];
  return m;
}

const char* level_name(uint8_t level) {
  switch (level) {
    case 0:
      return "exception";
    case 1:
      return "error";
    case 2:
      return "warning";
    case 3:
      return "info";
    default:
      return "message";
  }
}

Recipe::Recipe(const std::vector<std::string>& names, const std::vector<std::string>& types,
               const std::vector<std::string>& expected) {
  if (names.size() != types.size())
    throw ProtocolError("the controller answered " + std::to_string(types.size()) + " types for " +
                        std::to_string(names.size()) + " names");
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& t = types[i];
    using Kind = RecipeError::Kind;
    if (t == "NOT_FOUND")
      throw RecipeError(Kind::NotFound, names[i],
                        "the controller does not know RTDE field '" + names[i] + "' (NOT_FOUND)");
    if (t == "IN_USE")
      throw RecipeError(
          Kind::InUse, names[i],
          "RTDE input '" + names[i] + "' is IN_USE: another RTDE client (a ROS driver, ur_rtde, a fieldbus) owns it");
    const std::size_t size = type_size(t);
    if (size == 0)
      throw RecipeError(Kind::WrongType, names[i],
                        "RTDE field '" + names[i] + "' has type '" + t + "', which this client cannot decode");
    if (!expected.empty() && expected[i] != t)
      throw RecipeError(Kind::WrongType, names[i],
                        "RTDE field '" + names[i] + "' has type " + t + ", expected " + expected[i]);
    fields_.push_back({names[i], t, bytes_, size});
    bytes_ += size;
  }
}

FrameBuffer::Next FrameBuffer::next(Frame* out) {
  const std::size_t avail = end_ - begin_;
  if (avail < kHeaderSize) return Next::kNone;
  const uint8_t* p = buf_.data() + begin_;
  const std::size_t size = be::get_u16(p);
  if (size < kHeaderSize) return Next::kBadHeader;
  if (avail < size) return Next::kNone;
  out->type = p[2];
  out->payload = std::span<const uint8_t>(p + kHeaderSize, size - kHeaderSize);
  begin_ += size;
  return Next::kFrame;
}

void FrameBuffer::compact() {
  if (begin_ == 0) return;
  const std::size_t n = end_ - begin_;
  if (n > 0) std::memmove(buf_.data(), buf_.data() + begin_, n);
  begin_ = 0;
  end_ = n;
}

}  // namespace haptel::ur_rtde::rtde
