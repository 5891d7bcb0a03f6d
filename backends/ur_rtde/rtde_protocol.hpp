// The UR RTDE wire protocol (TCP 30004), as protocols.md §1.2 gives it from UR's RTDE_Python_Client_Library
// (rtde.py, serialize.py) and URCL (src/rtde/*.cpp): encoders for the requests, decoders for the replies,
// a frame splitter for the byte stream and output/input recipes with their field offsets. No sockets here.
//
// Framing: every package is [uint16 size][uint8 type][payload]; size counts the 3 header bytes too.
// Recipe ids: v2 output setup replies and v2 output data packages carry a uint8 recipe id; v1 outputs
// carry none. Input setup replies and input data packages carry one in both versions.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace haptel::ur_rtde::rtde {

// A reply that does not follow the protocol; thrown only during setup, never in the cycle.
struct ProtocolError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The controller refused one field of a recipe: it does not have it (NOT_FOUND: another controller
// version, a register range it lacks), another client owns it (IN_USE), or its type is not the one this
// client reads. A configuration problem of the set-up, not a broken connection.
struct RecipeError : ProtocolError {
  enum class Kind { NotFound, InUse, WrongType };
  RecipeError(Kind k, std::string f, const std::string& what) : ProtocolError(what), kind(k), field(std::move(f)) {}
  Kind kind;
  std::string field;
};

enum PackageType : uint8_t {
  kRequestProtocolVersion = 'V',  // 86
  kGetUrcontrolVersion = 'v',     // 118
  kTextMessage = 'M',             // 77
  kDataPackage = 'U',             // 85
  kSetupOutputs = 'O',            // 79
  kSetupInputs = 'I',             // 73
  kStart = 'S',                   // 83
  kPause = 'P',                   // 80
};

constexpr std::size_t kHeaderSize = 3;
constexpr std::size_t kMaxPackageSize = 65535;   // the uint16 size field
constexpr std::size_t kMaxNameListBytes = 2048;  // UR's limit on one setup request's name list

// Bytes one value of an RTDE type takes on the wire; 0 for a name that is not a type (NOT_FOUND, IN_USE,
// STRING, whose size no source gives).
std::size_t type_size(std::string_view type);

// One whole package: header + payload.
std::vector<uint8_t> package(uint8_t type, std::span<const uint8_t> payload);
std::vector<uint8_t> request_protocol_version(uint16_t version);
std::vector<uint8_t> get_urcontrol_version();
// v2: float64 frequency, then the comma-separated names; v1: the names only.
std::vector<uint8_t> setup_outputs(int protocol, double frequency_hz, const std::vector<std::string>& names);
std::vector<uint8_t> setup_inputs(const std::vector<std::string>& names);
std::vector<uint8_t> start();
std::vector<uint8_t> pause();

struct ControllerVersion {
  uint32_t major = 0, minor = 0, bugfix = 0, build = 0;
  bool e_series() const { return major >= 5; }
  // Data rate limit: 125 Hz on CB3, 500 Hz on e-Series (URCL rtde_client.h).
  double max_frequency_hz() const { return e_series() ? 500.0 : 125.0; }
  // RTDE registers 24..47 (the external-client range) exist from PolyScope 3.9 / 5.3 on (ur_rtde).
  bool has_upper_registers() const { return major > 5 || (major == 5 && minor >= 3) || (major == 3 && minor >= 9); }
  std::string text() const;
};

struct SetupReply {
  uint8_t recipe_id = 0;           // 0 when the reply carries none (v1 outputs)
  std::vector<std::string> types;  // one per requested name: a type, NOT_FOUND or IN_USE
};

struct TextMessage {
  uint8_t level = 3;  // 0 exception, 1 error, 2 warning, 3 info
  std::string message, source;
};

// Replies with a single uint8 "accepted" (V, S, P).
bool parse_accepted(std::span<const uint8_t> payload);
ControllerVersion parse_controller_version(std::span<const uint8_t> payload);
SetupReply parse_setup_reply(std::span<const uint8_t> payload, bool has_recipe_id);
TextMessage parse_text_message(std::span<const uint8_t> payload, int protocol);
const char* level_name(uint8_t level);

// A recipe: the fields of one setup, in order, with their byte offsets inside a data package's field
// block (after the recipe id, where there is one).
struct Field {
  std::string name, type;
  std::size_t offset = 0, size = 0;
};
class Recipe {
 public:
  Recipe() = default;
  // Throws ProtocolError naming the field when the controller answered NOT_FOUND / IN_USE, an unknown type,
  // a different count, or a type other than expected (when `expected` is not empty).
  Recipe(const std::vector<std::string>& names, const std::vector<std::string>& types,
         const std::vector<std::string>& expected = {});
  const std::vector<Field>& fields() const { return fields_; }
  std::size_t field_bytes() const { return bytes_; }

 private:
  std::vector<Field> fields_;
  std::size_t bytes_ = 0;
};

// Splits a TCP byte stream into packages without allocating. Bytes are appended at write_ptr(); next()
// hands out complete packages in order.
class FrameBuffer {
 public:
  struct Frame {
    uint8_t type = 0;
    std::span<const uint8_t> payload;
  };
  enum class Next { kNone, kFrame, kBadHeader };

  uint8_t* write_ptr() { return buf_.data() + end_; }
  std::size_t write_space() const { return buf_.size() - end_; }
  void commit(std::size_t n) { end_ += n; }
  // kFrame: *out is valid until the next call to next() or compact(). kBadHeader: a size field < 3, which
  // means the stream is out of step and cannot be trusted any more.
  Next next(Frame* out);
  // Moves the unread bytes to the front so write_space() is as large as possible.
  void compact();
  std::size_t buffered() const { return end_ - begin_; }
  void clear() { begin_ = end_ = 0; }

 private:
  std::array<uint8_t, 2 * (kMaxPackageSize + 1)> buf_{};
  std::size_t begin_ = 0, end_ = 0;
};

}  // namespace haptel::ur_rtde::rtde
