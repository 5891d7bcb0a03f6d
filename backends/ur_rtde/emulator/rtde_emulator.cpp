#include "rtde_emulator.hpp"

#include "primary_messages.hpp"
#include "urscript.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace haptel::ur_rtde::emulator {

namespace {

// rad/s²: how hard the controller brakes the arm when it stops a program itself (the RTDE watchdog, a
// dashboard stop) or holds it after a safety pause.
constexpr double kStopAccel = 10.0;

// ---- byte helpers (deliberately not the backend's)
void w16(std::vector<uint8_t>& b, uint16_t v) {
  b.push_back(static_cast<uint8_t>(v >> 8));
  b.push_back(static_cast<uint8_t>(v & 0xff));
}
void w32(std::vector<uint8_t>& b, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<uint8_t>((v >> s) & 0xff));
}
void wdouble(std::vector<uint8_t>& b, double d) {
  uint64_t v;
  std::memcpy(&v, &d, 8);
  for (int s = 56; s >= 0; s -= 8) b.push_back(static_cast<uint8_t>((v >> s) & 0xff));
}
uint32_t r32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
double rdouble(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  double d;
  std::memcpy(&d, &v, 8);
  return d;
}

std::vector<uint8_t> frame(char type, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> f;
  w16(f, static_cast<uint16_t>(payload.size() + 3));
  f.push_back(static_cast<uint8_t>(type));
  f.insert(f.end(), payload.begin(), payload.end());
  return f;
}

int listen_tcp(const std::string& host, uint16_t* port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    ::close(fd);
    throw std::runtime_error("emulator: '" + host + "' is not an IPv4 address");
  }
  a.sin_port = htons(*port);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 8) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error("emulator: cannot listen on " + host + ":" + std::to_string(*port) + ": " +
                             std::strerror(e));
  }
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  *port = ntohs(a.sin_port);
  return fd;
}

void send_bytes(int fd, const std::vector<uint8_t>& b) {
  std::size_t off = 0;
  while (off < b.size()) {
    const ssize_t k = ::send(fd, b.data() + off, b.size() - off, MSG_NOSIGNAL);
    if (k <= 0) return;  // the client went away; the read side notices
    off += static_cast<std::size_t>(k);
  }
}

std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream ss(s);
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

// "prefixN" with N in [0, max]
std::optional<int> register_index(const std::string& name, const std::string& prefix, int max) {
  if (name.rfind(prefix, 0) != 0) return std::nullopt;
  const std::string digits = name.substr(prefix.size());
  if (digits.empty() || digits.size() > 2 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return std::nullopt;
  const int n = std::stoi(digits);
  if (n > max) return std::nullopt;
  return n;
}

// ---- URScript checks: what the controller's compiler would reject.
const std::set<std::string> kUrScriptFunctions = {"speedj",
                                                  "stopj",
                                                  "speedl",
                                                  "stopl",
                                                  "servoj",
                                                  "movej",
                                                  "movel",
                                                  "sync",
                                                  "sleep",
                                                  "textmsg",
                                                  "popup",
                                                  "read_input_integer_register",
                                                  "read_input_float_register",
                                                  "read_input_boolean_register",
                                                  "write_output_integer_register",
                                                  "write_output_float_register",
                                                  "write_output_boolean_register",
                                                  "rtde_set_watchdog",
                                                  "get_actual_joint_positions",
                                                  "get_actual_joint_speeds",
                                                  "get_steptime",
                                                  "norm",
                                                  "abs"};

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// Names of the calls in one line of code: identifiers directly followed by '(' (spaces allowed).
std::vector<std::string> called_names(const std::string& code) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < code.size()) {
    if (std::isalpha(static_cast<unsigned char>(code[i])) || code[i] == '_') {
      std::size_t j = i;
      while (j < code.size() && (std::isalnum(static_cast<unsigned char>(code[j])) || code[j] == '_')) ++j;
      std::size_t k = j;
      while (k < code.size() && code[k] == ' ') ++k;
      if (k < code.size() && code[k] == '(') out.push_back(code.substr(i, j - i));
      i = j;
    } else {
      ++i;
    }
  }
  return out;
}

// A whole number literal ("-12", "0.5"); nullopt for anything else.
std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') return std::nullopt;
  return v;
}

// A program the controller's compiler rejects: what the emulator's log says, and the runtime exception
// the controller sends for it (line, column, text in the controller's own wording).
struct LintError {
  std::string what;  // "" when the program passed
  int32_t line = 0, column = 0;
  std::string controller_text;
};

LintError syntax_error(std::size_t index, const std::vector<std::string>& lines, const std::string& what) {
  const std::string code = index < lines.size() ? lines[index] : "";
  return {what, static_cast<int32_t>(index + 1), 0, syntax_error_text(static_cast<int64_t>(index + 1), code)};
}

LintError lint_urscript(const std::string& text, const std::vector<std::string>& missing) {
  std::vector<std::string> lines;
  {
    std::stringstream ss(text);
    std::string l;
    while (std::getline(ss, l)) lines.push_back(l);
  }
  if (text.empty() || text.back() != '\n')
    return syntax_error(lines.empty() ? 0 : lines.size() - 1, lines, "the program does not end with a newline");
  if (lines.empty() || !(lines.front().rfind("def ", 0) == 0 || lines.front().rfind("sec ", 0) == 0))
    return syntax_error(0, lines, "first line is not 'def'/'sec' in column 0");
  if (lines.back() != "end") return syntax_error(lines.size() - 1, lines, "last line is not 'end' in column 0");
  std::set<std::string> defined;
  int depth = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string raw = lines[i];
    const std::string code = trim(strip_comment(raw));
    if (code.empty()) continue;
    const std::string at = "line " + std::to_string(i + 1);
    if (i > 0 && i + 1 < lines.size() && !(raw[0] == ' ' || raw[0] == '\t'))
      return syntax_error(i, lines, at + " of the body is not indented");
    const auto first = code.substr(0, code.find_first_of(" (:"));
    const bool opener =
        first == "def" || first == "sec" || first == "thread" || first == "while" || first == "if" || first == "for";
    if ((opener || first == "elif" || first == "else") && code.back() != ':')
      return syntax_error(i, lines, at + ": block header without ':'");
    if (first == "def" || first == "sec" || first == "thread") {
      const auto names = called_names(code.substr(first.size()));
      if (!names.empty()) defined.insert(names.front());
    }
    if (opener) ++depth;
    if (code == "end" && --depth < 0) return syntax_error(i, lines, at + ": 'end' without a block");
    // calls outside string literals
    std::string unquoted;
    bool quoted = false;
    for (char c : code) {
      if (c == '"')
        quoted = !quoted;
      else if (!quoted)
        unquoted += c;
    }
    for (const std::string& name : called_names(unquoted)) {
      if (name == "def" || name == "sec" || name == "thread" || name == "if" || name == "elif" || name == "while" ||
          name == "and" || name == "or" || name == "not")
        continue;
      const bool known =
          kUrScriptFunctions.count(name) && std::find(missing.begin(), missing.end(), name) == missing.end();
      if (!known && !defined.count(name)) {
        const std::size_t column = raw.find(name + "(") == std::string::npos ? raw.find(name) : raw.find(name + "(");
        return {at + ": unknown function '" + name + "'", static_cast<int32_t>(i + 1),
                static_cast<int32_t>(column == std::string::npos ? 0 : column + 1),
                "compile_error_name_not_found:" + name + ":"};
      }
    }
  }
  if (depth != 0)
    return syntax_error(lines.size() - 1, lines, "unbalanced blocks (" + std::to_string(depth) + " not closed)");
  return {};
}

// "def NAME():" -> NAME
std::string program_name(const std::string& text) {
  const std::size_t open = text.find('(');
  if (text.size() < 5 || open == std::string::npos || open < 4) return "";
  return text.substr(4, open - 4);
}

std::map<std::string, double> top_level_constants(const std::string& text) {
  std::map<std::string, double> c;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) {
    // "  name = <number>" at the first indentation level
    if (l.size() < 3 || l[0] != ' ' || l[1] != ' ' || l[2] == ' ') continue;
    const std::size_t eq = l.find(" = ");
    if (eq == std::string::npos) continue;
    const std::string name = l.substr(2, eq - 2);
    if (name.empty() || !std::all_of(name.begin(), name.end(),
                                     [](char ch) { return std::islower(static_cast<unsigned char>(ch)) || ch == '_'; }))
      continue;
    if (const auto v = number(l.substr(eq + 3))) c[name] = *v;
  }
  return c;
}

}  // namespace

struct RtdeEmulator::Impl {
  RtdeEmulatorOptions opt;
  int rtde_listen = -1, script_listen = -1, primary_listen = -1, dashboard_listen = -1;
  // one RTDE client at a time
  int client = -1;
  std::vector<uint8_t> rx;
  int protocol = 1;
  bool started = false;
  double frequency = 0;
  int decimation = 1;
  uint64_t tick_count = 0;
  std::vector<std::pair<std::string, std::string>> outputs;  // name, type
  struct InputRecipe {
    std::vector<std::pair<std::string, std::string>> fields;
  };
  std::map<uint8_t, InputRecipe> inputs;
  uint8_t next_input_id = 3;
  std::map<std::string, double> input_update_time;  // variable -> controller time of its last update

  struct ScriptConn {
    int fd;
    std::string text;
    bool primary = false;  // robot messages go to primary-interface clients only
  };
  std::vector<ScriptConn> script_clients;
  std::vector<ScriptConn> dashboard_clients;

  // robot
  std::array<double, 6> q{}, qd{}, target{}, current{};
  std::array<double, 6> actual_qd{};  // qd is the commanded velocity; the arm's own, with a plant
  bool frozen = false;
  int32_t robot_mode = 7, safety_mode = 1;
  std::array<int32_t, 48> in_int{}, out_int{};
  std::array<double, 48> in_double{}, out_double{};

  // program
  // The controller's side of a running program: what the interpreter's built-ins act on.
  struct Controller : UrScriptHost {
    Impl* m;
    explicit Controller(Impl* impl) : m(impl) {}
    int32_t read_input_int(int n) override { return m->in_int[static_cast<std::size_t>(n)]; }
    double read_input_float(int n) override { return m->in_double[static_cast<std::size_t>(n)]; }
    void write_output_int(int n, int32_t v) override { m->out_int[static_cast<std::size_t>(n)] = v; }
    void write_output_float(int n, double v) override { m->out_double[static_cast<std::size_t>(n)] = v; }
    void speedj(const std::array<double, 6>& qd, double accel) override {
      m->program->goal = qd;
      m->program->goal_accel = accel;
    }
    void stopj(double accel) override {
      m->program->goal = {};
      m->program->goal_accel = accel;
    }
    bool at_rest() const override {
      return std::all_of(m->qd.begin(), m->qd.end(), [](double v) { return v == 0; });
    }
    void rtde_set_watchdog(const std::string& variable, double min_hz, const std::string& action) override {
      m->program->wd_var = variable;
      m->program->wd_hz = min_hz;
      m->program->wd_action = action;
      m->input_update_time[variable] = m->time_s();  // it starts counting when it is called
    }
    void textmsg(const std::string& text) override { m->to_primary(text_message(m->now_us(), text)); }
  };
  struct Program {
    std::string kind, name;
    int base = 0;  // the haptel program's register base (for the end reason's label)
    std::shared_ptr<UrScriptProgram> script;
    std::array<double, 6> goal{};  // the joint speeds speedj / stopj command
    double goal_accel = 10.0;
    std::string wd_var, wd_action;
    double wd_hz = 0;
    bool stopping = false;  // the controller ends it (RTDE watchdog, dashboard stop): the arm stops first
    std::string end_reason;
    std::size_t record = 0;  // its entry in snap.programs
  };
  std::optional<Program> program;
  bool paused_by_safety = false;

  bool drop = false, stream_paused = false, quit = false;
  std::vector<std::vector<uint8_t>> pending_text;
  RtdeSnapshot snap;  // the observable record, updated in place
  double dt = 0.008;
  double time_s() const { return opt.boot_time_s + static_cast<double>(tick_count) * dt; }
  bool upper() const {
    return opt.major > 5 || (opt.major == 5 && opt.minor >= 3) || (opt.major == 3 && opt.minor >= 9);
  }
  int max_reg() const { return upper() ? 47 : 23; }

  void error(const std::string& e) { snap.protocol_errors.push_back(e); }
  uint64_t now_us() const { return static_cast<uint64_t>(std::llround(time_s() * 1e6)); }
  void to_primary(const std::vector<uint8_t>& package) {
    for (const auto& sc : script_clients)
      if (sc.primary && sc.fd >= 0) send_bytes(sc.fd, package);
  }
  std::vector<uint8_t> robot_state() const {
    RobotModeData m;
    m.timestamp_us = now_us();
    m.protective_stopped = safety_mode == 3;
    m.emergency_stopped = safety_mode >= 6 && safety_mode <= 7;
    m.program_running = program.has_value() && !paused_by_safety;
    m.program_paused = program.has_value() && paused_by_safety;
    m.robot_mode = static_cast<uint8_t>(robot_mode);
    return robot_state_package(m);
  }
  void accept_script(int listen_fd, bool primary) {
    const int c = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
    if (c < 0) return;
    // Both interfaces start with the version message, then stream robot state at 10 Hz.
    send_bytes(c, version_message(now_us(), static_cast<uint8_t>(opt.major), static_cast<uint8_t>(opt.minor),
                                  static_cast<int32_t>(opt.bugfix), static_cast<int32_t>(opt.build)));
    send_bytes(c, robot_state());
    script_clients.push_back({c, "", primary});
  }

  std::string output_type(const std::string& n) const {
    if (auto it = opt.answer_type.find(n); it != opt.answer_type.end()) return it->second;
    static const std::map<std::string, std::string> kTypes = {
        {"timestamp", "DOUBLE"},         {"actual_q", "VECTOR6D"},        {"actual_qd", "VECTOR6D"},
        {"actual_current", "VECTOR6D"},  {"target_q", "VECTOR6D"},        {"target_qd", "VECTOR6D"},
        {"target_current", "VECTOR6D"},  {"actual_TCP_pose", "VECTOR6D"}, {"actual_TCP_force", "VECTOR6D"},
        {"robot_mode", "INT32"},         {"safety_mode", "INT32"},        {"runtime_state", "UINT32"},
        {"joint_mode", "VECTOR6INT32"},  {"speed_scaling", "DOUBLE"},     {"robot_status_bits", "UINT32"},
        {"safety_status_bits", "UINT32"}};
    if (auto it = kTypes.find(n); it != kTypes.end()) return it->second;
    if (register_index(n, "output_int_register_", max_reg())) return "INT32";
    if (register_index(n, "output_double_register_", max_reg())) return "DOUBLE";
    return "NOT_FOUND";
  }
  std::string input_type(const std::string& n) const {
    if (std::find(opt.in_use.begin(), opt.in_use.end(), n) != opt.in_use.end()) return "IN_USE";
    if (register_index(n, "input_int_register_", max_reg())) return "INT32";
    if (register_index(n, "input_double_register_", max_reg())) return "DOUBLE";
    if (n == "speed_slider_mask") return "UINT32";
    if (n == "speed_slider_fraction") return "DOUBLE";
    return "NOT_FOUND";
  }
  uint32_t runtime_state() const {
    if (!program) return 1;          // stopped
    if (paused_by_safety) return 4;  // paused
    return 2;                        // playing
  }

  void close_client() {
    if (client >= 0) ::close(client);
    client = -1;
    rx.clear();
    started = false;
    outputs.clear();
    inputs.clear();
    snap.client_connected = false;
    snap.streaming = false;
  }

  void handle_package(char type, const uint8_t* p, std::size_t n, const std::vector<uint8_t>& raw) {
    if (type != 'U') {
      std::string tag(1, type);
      if (type == 'V' && n == 2) tag += std::to_string((p[0] << 8) | p[1]);
      snap.requests.push_back(tag);
      snap.raw_setup.push_back(raw);
    }
    switch (type) {
      case 'V': {
        if (n != 2) return error("V with " + std::to_string(n) + "-byte payload");
        const int v = (p[0] << 8) | p[1];
        const bool ok = v == 1 || (v == 2 && opt.accept_v2);
        if (ok) protocol = v;
        snap.protocol = protocol;
        send_bytes(client, frame('V', {static_cast<uint8_t>(ok ? 1 : 0)}));
        return;
      }
      case 'v': {
        if (n != 0) error("v with a payload");
        std::vector<uint8_t> b;
        w32(b, opt.major);
        w32(b, opt.minor);
        w32(b, opt.bugfix);
        w32(b, opt.build);
        send_bytes(client, frame('v', b));
        return;
      }
      case 'O': {
        std::size_t at = 0;
        const double max_f = opt.major >= 5 ? 500.0 : 125.0;
        if (protocol >= 2) {
          if (n < 8) return error("v2 O without a frequency");
          frequency = rdouble(p);
          snap.requested_frequency = frequency;
          at = 8;
          if (frequency == 0) frequency = max_f;
          if (!(frequency > 0 && frequency <= max_f))
            error("O frequency " + std::to_string(frequency) + " outside (0, max]");
        } else {
          frequency = max_f;
          snap.requested_frequency = -1;
        }
        decimation = std::max(1, static_cast<int>(std::lround(max_f / frequency)));
        const auto names = split_names(std::string(reinterpret_cast<const char*>(p + at), n - at));
        snap.output_names = names;
        outputs.clear();
        std::string types;
        for (const auto& nm : names) {
          const std::string t = output_type(nm);
          outputs.emplace_back(nm, t);
          types += (types.empty() ? "" : ",") + t;
        }
        std::vector<uint8_t> b;
        if (protocol >= 2) b.push_back(opt.output_recipe_id);
        b.insert(b.end(), types.begin(), types.end());
        send_bytes(client, frame('O', b));
        return;
      }
      case 'I': {
        const auto names = split_names(std::string(reinterpret_cast<const char*>(p), n));
        snap.input_names = names;
        InputRecipe r;
        std::string types;
        bool usable = true;
        for (const auto& nm : names) {
          const std::string t = input_type(nm);
          if (t == "NOT_FOUND" || t == "IN_USE") usable = false;
          r.fields.emplace_back(nm, t);
          types += (types.empty() ? "" : ",") + t;
        }
        const uint8_t id = usable ? next_input_id++ : 0;
        if (usable) inputs[id] = r;
        std::vector<uint8_t> b{id};
        b.insert(b.end(), types.begin(), types.end());
        send_bytes(client, frame('I', b));
        return;
      }
      case 'S': {
        const bool ok = !outputs.empty() &&
                        std::none_of(outputs.begin(), outputs.end(), [](auto& f) { return f.second == "NOT_FOUND"; });
        started = ok;
        snap.streaming = ok;
        send_bytes(client, frame('S', {static_cast<uint8_t>(ok ? 1 : 0)}));
        return;
      }
      case 'P':
        started = false;
        snap.streaming = false;
        send_bytes(client, frame('P', {1}));
        return;
      case 'U': {
        ++snap.input_packages;
        if (n < 1) return error("U without a recipe id");
        auto it = inputs.find(p[0]);
        if (it == inputs.end()) return error("U for unknown input recipe " + std::to_string(p[0]));
        std::size_t need = 1;
        for (const auto& f : it->second.fields) need += f.second == "INT32" || f.second == "UINT32" ? 4 : 8;
        if (n != need)
          return error("U of " + std::to_string(n) + " payload bytes, recipe needs " + std::to_string(need));
        std::size_t at = 1;
        for (const auto& [name, t] : it->second.fields) {
          if (auto i = register_index(name, "input_int_register_", 47))
            in_int[static_cast<std::size_t>(*i)] = static_cast<int32_t>(r32(p + at));
          if (auto i = register_index(name, "input_double_register_", 47))
            in_double[static_cast<std::size_t>(*i)] = rdouble(p + at);
          input_update_time[name] = time_s();
          at += t == "INT32" || t == "UINT32" ? 4 : 8;
        }
        refresh_snapshot();  // registers are observable as soon as they are written
        return;
      }
      case 'M':
        return;  // a client may send text messages; nothing to do
      default:
        error(std::string("unknown package type '") + type + "'");
    }
  }

  void read_client() {
    uint8_t buf[8192];
    const ssize_t k = ::recv(client, buf, sizeof buf, MSG_DONTWAIT);
    if (k == 0) return close_client();
    if (k < 0) {
      if (errno != EAGAIN && errno != EINTR) close_client();
      return;
    }
    rx.insert(rx.end(), buf, buf + k);
    while (rx.size() >= 3) {
      const std::size_t size = (std::size_t{rx[0]} << 8) | rx[1];
      if (size < 3) {
        error("package size field " + std::to_string(size) + " < 3");
        return close_client();
      }
      if (rx.size() < size) break;
      const std::vector<uint8_t> raw(rx.begin(), rx.begin() + static_cast<long>(size));
      handle_package(static_cast<char>(rx[2]), rx.data() + 3, size - 3, raw);
      if (client < 0) return;
      rx.erase(rx.begin(), rx.begin() + static_cast<long>(size));
    }
  }

  void start_program(const std::string& text) {
    ReceivedProgram rp;
    rp.text = text;
    const LintError lint = lint_urscript(text, opt.missing_functions);
    rp.lint_error = lint.what;
    const auto c = top_level_constants(text);
    // The haptel control program, a label for the record (and its register base, for the end's label):
    // its constants and its rtde_set_watchdog("input_int_register_<N>", ...). It runs interpreted.
    int wd_reg = -1;
    const std::string wd_call = "rtde_set_watchdog(\"input_int_register_";
    if (const std::size_t at = text.find(wd_call); at != std::string::npos) {
      const std::size_t digits = at + wd_call.size();
      if (const auto reg = number(text.substr(digits, text.find('"', digits) - digits)))
        wd_reg = static_cast<int>(*reg);
    }
    const bool haptel = lint.what.empty() && wd_reg >= 0 && c.count("session") && c.count("accel") &&
                        c.count("stop_accel") && c.count("step") && c.count("command_timeout");
    rp.kind = haptel                                                                                ? "haptel"
              : text.find("stopj(") != std::string::npos && text.find("while") == std::string::npos ? "stop"
                                                                                                    : "other";
    rp.name = program_name(text);
    UrScriptError parse_error;
    std::shared_ptr<UrScriptProgram> script;
    if (lint.what.empty()) script = UrScriptProgram::parse(text, &parse_error);
    if (lint.what.empty() && !script) rp.lint_error = "does not parse: " + parse_error.text;
    snap.programs.push_back(rp);
    if (!lint.what.empty()) {
      // The controller's compiler rejects it; the old program keeps running.
      to_primary(runtime_exception_message(now_us(), lint.line, lint.column, lint.controller_text));
      return;
    }
    if (!script) {
      to_primary(runtime_exception_message(now_us(), parse_error.line, parse_error.column, parse_error.text));
      return;
    }
    if (program) end_program("replaced");
    to_primary(key_message(now_us(), 0, 0, "PROGRAM_XXX_STARTED", rp.name));
    Program pr;
    pr.kind = rp.kind;
    pr.name = rp.name;
    pr.base = std::max(0, wd_reg);
    pr.script = std::move(script);
    pr.record = snap.programs.size() - 1;
    pr.goal = qd;  // a new program takes over the motion where it is
    snap.program_kind = rp.kind;
    program = pr;
    paused_by_safety = false;
  }

  void read_script(ScriptConn& sc) {
    char buf[4096];
    const ssize_t k = ::recv(sc.fd, buf, sizeof buf, MSG_DONTWAIT);
    if (k <= 0) {
      if (k < 0 && (errno == EAGAIN || errno == EINTR)) return;
      if (!trim(sc.text).empty())
        error("script connection closed with an incomplete program: " + sc.text.substr(0, 60));
      ::close(sc.fd);
      sc.fd = -1;
      return;
    }
    sc.text.append(buf, static_cast<std::size_t>(k));
    for (;;) {
      const std::size_t nl = sc.text.find('\n');
      if (nl == std::string::npos) return;
      if (sc.text.rfind("def ", 0) == 0 || sc.text.rfind("sec ", 0) == 0) {
        const std::size_t end = sc.text.find("\nend\n");
        if (end == std::string::npos) return;
        start_program(sc.text.substr(0, end + 5));
        sc.text.erase(0, end + 5);
      } else {
        const std::string line = sc.text.substr(0, nl + 1);
        sc.text.erase(0, nl + 1);
        if (!trim(line).empty()) start_program("def one_line():\n  " + trim(line) + "\nend\n");
      }
    }
  }

  // The dashboard server (port 29999): a welcome line, then one reply line per command line. Only what
  // a driver asks before sending a program; an e-Series answers "is in remote control", a CB3 has no
  // such command.
  std::string dashboard_reply(const std::string& command) {
    static const std::map<int32_t, std::string> kRobotModes = {
        {-1, "NO_CONTROLLER"}, {0, "DISCONNECTED"}, {1, "CONFIRM_SAFETY"}, {2, "BOOTING"}, {3, "POWER_OFF"},
        {4, "POWER_ON"},       {5, "IDLE"},         {6, "BACKDRIVE"},      {7, "RUNNING"}};
    static const std::map<int32_t, std::string> kSafetyModes = {{1, "NORMAL"},
                                                                {2, "REDUCED"},
                                                                {3, "PROTECTIVE_STOP"},
                                                                {4, "RECOVERY"},
                                                                {5, "SAFEGUARD_STOP"},
                                                                {6, "SYSTEM_EMERGENCY_STOP"},
                                                                {7, "ROBOT_EMERGENCY_STOP"},
                                                                {8, "VIOLATION"},
                                                                {9, "FAULT"}};
    const bool e_series = opt.major >= 5;
    if (command == "is in remote control")
      return e_series ? (opt.remote_control ? "true" : "false") : "could not understand: '" + command + "'";
    if (command == "robotmode") {
      const auto it = kRobotModes.find(robot_mode);
      return "Robotmode: " + (it == kRobotModes.end() ? std::to_string(robot_mode) : it->second);
    }
    if (command == "safetymode" || command == "safetystatus") {
      const auto it = kSafetyModes.find(safety_mode);
      return (command == "safetymode" ? "Safetymode: " : "Safetystatus: ") +
             (it == kSafetyModes.end() ? std::to_string(safety_mode) : it->second);
    }
    if (command == "running") return std::string("Program running: ") + (program ? "true" : "false");
    if (command == "programState")
      return program ? (paused_by_safety ? "PAUSED " : "PLAYING ") + program->name + ".urp" : "STOPPED <unnamed>";
    if (command == "get robot model") return "UR5";
    if (command == "PolyscopeVersion")
      return "URSoftware " + std::to_string(opt.major) + "." + std::to_string(opt.minor) + "." +
             std::to_string(opt.bugfix) + "." + std::to_string(opt.build);
    if (command == "stop") {
      if (!program) return "Failed to execute: stop";
      program->stopping = true;
      program->end_reason = "dashboard stop";
      return "Stopped";
    }
    if (command == "play") {
      if (!program || !paused_by_safety || safety_mode != 1) return "Failed to execute: play";
      paused_by_safety = false;  // resumes the program a protective stop paused
      return "Starting program";
    }
    if (command == "unlock protective stop") {
      if (safety_mode != 3) return "Cannot unlock protective stop until 5s after occurrence. Always inspect cause";
      safety_mode = 1;
      return "Protective stop releasing";
    }
    if (command == "close popup") return "closing popup";
    if (command == "quit") return "Disconnected";
    return "could not understand: '" + command + "'";
  }
  void read_dashboard(ScriptConn& dc) {
    char buf[1024];
    const ssize_t k = ::recv(dc.fd, buf, sizeof buf, MSG_DONTWAIT);
    if (k <= 0) {
      if (k < 0 && (errno == EAGAIN || errno == EINTR)) return;
      ::close(dc.fd);
      dc.fd = -1;
      return;
    }
    dc.text.append(buf, static_cast<std::size_t>(k));
    for (std::size_t nl; (nl = dc.text.find('\n')) != std::string::npos;) {
      const std::string command = trim(dc.text.substr(0, nl));
      dc.text.erase(0, nl + 1);
      snap.dashboard_commands.push_back(command);
      const std::string reply = dashboard_reply(command) + "\n";
      send_bytes(dc.fd, std::vector<uint8_t>(reply.begin(), reply.end()));
    }
  }

  // speedj / stopj: accelerate towards `goal` at `a` on the leading axis, the others scaled to arrive together.
  void approach(const std::array<double, 6>& goal, double a) {
    double lead = 0;
    for (int i = 0; i < 6; ++i)
      lead = std::max(lead, std::fabs(goal[static_cast<std::size_t>(i)] - qd[static_cast<std::size_t>(i)]));
    const double k = lead <= a * dt ? 1.0 : a * dt / lead;
    for (std::size_t i = 0; i < 6; ++i) {
      const double before = qd[i];
      qd[i] += (goal[i] - qd[i]) * k;
      q[i] += 0.5 * (before + qd[i]) * dt;
    }
    target = goal;
  }

  // The arm moves under the commanded velocities: integrated by approach(), or the plant's own.
  void move_plant() {
    if (!opt.plant || frozen) {
      actual_qd = qd;
      return;
    }
    PlantSample ps;
    opt.plant(qd, ps);
    q = ps.q;
    actual_qd = ps.qd;
    current = ps.current_A;
    if (ps.protective_stop && (safety_mode == 1 || safety_mode == 2)) {
      safety_mode = 3;
      to_primary(runtime_exception_message(now_us(), 0, 0, "protective stop: the arm met more than its limits"));
    }
  }

  void end_program(const std::string& why) {
    if (why == "rtde watchdog")
      to_primary(runtime_exception_message(now_us(), 0, 0, "RTDE input watchdog timeout: " + program->wd_var));
    to_primary(key_message(now_us(), 0, 0, "PROGRAM_XXX_STOPPED", program->name));
    snap.program_end = why;
    snap.program_ends.push_back(program->kind + ": " + why);
    program.reset();
  }

  // One controller step of the running program, then the arm moves as its speedj / stopj say.
  void run_program() {
    Program& p = *program;
    if (!p.wd_var.empty() && p.wd_hz > 0 && p.wd_action != "ignore" &&
        time_s() - input_update_time[p.wd_var] > 1.0 / p.wd_hz) {
      p.stopping = true;  // the controller stops the program: the arm decelerates
      p.end_reason = "rtde watchdog";
      approach({}, kStopAccel);
      return;
    }
    Controller host(this);
    const UrScriptProgram::Status st = p.script->step(host, dt);
    approach(p.goal, p.goal_accel);
    if (st == UrScriptProgram::Status::kEnded) {
      const int32_t state = out_int[static_cast<std::size_t>(p.base)];
      end_program(p.kind != "haptel" ? "done" : state == 3 ? "stop command" : state == 4 ? "command timeout" : "done");
    } else if (st == UrScriptProgram::Status::kFailed) {
      const UrScriptError& e = p.script->error();
      to_primary(runtime_exception_message(now_us(), e.line, e.column, e.text));
      if (p.record < snap.programs.size()) snap.programs[p.record].runtime_error = e.text;
      end_program("runtime error");
    }
  }

  void tick() {
    ++tick_count;
    const std::array<double, 6> zero{};
    if (frozen) {
      // values published as set
    } else if (safety_mode != 1 && safety_mode != 2) {
      qd = zero;  // protective / emergency stop: the arm is held
      target = zero;
      if (program) paused_by_safety = true;
    } else if (!program) {
      if (std::any_of(qd.begin(), qd.end(), [](double v) { return v != 0; })) approach(zero, 5.0);
    } else if (program->stopping || paused_by_safety) {
      approach(zero, kStopAccel);
      if (program->stopping && std::all_of(qd.begin(), qd.end(), [](double v) { return v == 0; }))
        end_program(program->end_reason);
    } else {
      run_program();
    }
    move_plant();
    if (client >= 0 && started && !stream_paused && tick_count % static_cast<uint64_t>(decimation) == 0) send_data();
    if (tick_count % static_cast<uint64_t>(std::max(1L, std::lround(0.1 / dt))) == 0) {
      const std::vector<uint8_t> state = robot_state();
      for (const auto& sc : script_clients)
        if (sc.fd >= 0) send_bytes(sc.fd, state);
    }
    refresh_snapshot();
  }

  void send_data() {
    std::vector<uint8_t> b;
    if (protocol >= 2) b.push_back(opt.output_recipe_id);
    for (const auto& [name, type] : outputs) {
      auto vec = [&](const std::array<double, 6>& v) {
        for (double x : v) wdouble(b, x);
      };
      if (name == "timestamp")
        wdouble(b, time_s());
      else if (name == "actual_q" || name == "target_q")
        vec(q);
      else if (name == "actual_qd")
        vec(actual_qd);
      else if (name == "target_qd")
        vec(target);
      else if (name == "actual_current" || name == "target_current")
        vec(current);
      else if (name == "robot_mode")
        w32(b, static_cast<uint32_t>(robot_mode));
      else if (name == "safety_mode")
        w32(b, static_cast<uint32_t>(safety_mode));
      else if (name == "runtime_state")
        w32(b, runtime_state());
      else if (auto i = register_index(name, "output_int_register_", 47))
        w32(b, static_cast<uint32_t>(out_int[static_cast<std::size_t>(*i)]));
      else if (auto k = register_index(name, "output_double_register_", 47))
        wdouble(b, out_double[static_cast<std::size_t>(*k)]);
      else if (type == "DOUBLE")
        wdouble(b, 0.0);
      else if (type == "VECTOR6D")
        vec({});
      else if (type == "VECTOR6INT32")
        for (int j = 0; j < 6; ++j) w32(b, 253);
      else
        w32(b, 0);
    }
    send_bytes(client, frame('U', b));
    ++snap.data_packages_sent;
  }

  void refresh_snapshot() {
    snap.time_s = time_s();
    snap.q = q;
    snap.qd = actual_qd;
    snap.target_qd = target;
    snap.robot_mode = robot_mode;
    snap.safety_mode = safety_mode;
    snap.runtime_state = runtime_state();
    snap.in_int = in_int;
    snap.in_double = in_double;
    snap.out_int = out_int;
    snap.program_running = program.has_value();
  }
};

RtdeEmulator::RtdeEmulator(RtdeEmulatorOptions o) : impl_(new Impl) {
  impl_->opt = o;
  impl_->next_input_id = o.first_input_recipe_id;
  impl_->q = o.q0;
  impl_->current = o.current_A;
  impl_->robot_mode = o.robot_mode;
  impl_->safety_mode = o.safety_mode;
  step_s_ = step_s_for(o.major);
  impl_->dt = step_s_;
  rtde_port_ = o.rtde_port;
  script_port_ = o.secondary_port;
  primary_port_ = o.primary_port;
  dashboard_port_ = o.dashboard_port;
  try {
    impl_->rtde_listen = listen_tcp(o.bind_host, &rtde_port_);
    impl_->script_listen = listen_tcp(o.bind_host, &script_port_);
    impl_->primary_listen = listen_tcp(o.bind_host, &primary_port_);
    impl_->dashboard_listen = listen_tcp(o.bind_host, &dashboard_port_);
  } catch (...) {
    for (int fd : {impl_->rtde_listen, impl_->script_listen, impl_->primary_listen, impl_->dashboard_listen})
      if (fd >= 0) ::close(fd);
    delete impl_;
    throw;
  }
  impl_->refresh_snapshot();
  thread_ = std::thread([this] { run(); });
}

RtdeEmulator::~RtdeEmulator() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    impl_->quit = true;
  }
  thread_.join();
  impl_->close_client();
  for (auto& sc : impl_->script_clients)
    if (sc.fd >= 0) ::close(sc.fd);
  for (auto& dc : impl_->dashboard_clients)
    if (dc.fd >= 0) ::close(dc.fd);
  ::close(impl_->rtde_listen);
  ::close(impl_->script_listen);
  ::close(impl_->primary_listen);
  ::close(impl_->dashboard_listen);
  delete impl_;
}

void RtdeEmulator::run() {
  using clock = std::chrono::steady_clock;
  auto next_tick = clock::now() + std::chrono::nanoseconds(static_cast<int64_t>(step_s_ * 1e9));
  for (;;) {
    std::vector<pollfd> fds;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (impl_->quit) return;
      fds.push_back({impl_->rtde_listen, POLLIN, 0});
      fds.push_back({impl_->script_listen, POLLIN, 0});
      fds.push_back({impl_->client, POLLIN, 0});  // fd -1 is ignored by poll
      fds.push_back({impl_->dashboard_listen, POLLIN, 0});
      fds.push_back({impl_->primary_listen, POLLIN, 0});
      for (const auto& sc : impl_->script_clients) fds.push_back({sc.fd, POLLIN, 0});
      for (const auto& dc : impl_->dashboard_clients) fds.push_back({dc.fd, POLLIN, 0});
    }
    const auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(next_tick - clock::now()).count();
    timespec ts{static_cast<time_t>(std::max<int64_t>(0, wait) / 1000000000),
                static_cast<long>(std::max<int64_t>(0, wait) % 1000000000)};
    ppoll(fds.data(), fds.size(), &ts, nullptr);
    std::lock_guard<std::mutex> lock(mutex_);
    Impl& m = *impl_;
    if (fds[0].revents & POLLIN) {
      const int c = ::accept4(m.rtde_listen, nullptr, nullptr, SOCK_CLOEXEC);
      if (c >= 0) {
        m.close_client();  // one RTDE client at a time: a new one replaces the old
        const int one = 1;
        setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        m.client = c;
        m.protocol = 1;  // until negotiated
        m.snap.client_connected = true;
      }
    }
    if (fds[1].revents & POLLIN) m.accept_script(m.script_listen, false);
    if (fds[4].revents & POLLIN) m.accept_script(m.primary_listen, true);
    if (fds[2].fd >= 0 && fds[2].fd == m.client && (fds[2].revents & (POLLIN | POLLHUP | POLLERR))) m.read_client();
    if (fds[3].revents & POLLIN) {
      const int c = ::accept4(m.dashboard_listen, nullptr, nullptr, SOCK_CLOEXEC);
      if (c >= 0) {
        const std::string hello = "Connected: Universal Robots Dashboard Server\n";
        send_bytes(c, std::vector<uint8_t>(hello.begin(), hello.end()));
        m.dashboard_clients.push_back({c, ""});
      }
    }
    for (std::size_t i = 5; i < fds.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      for (auto& sc : m.script_clients)
        if (sc.fd == fds[i].fd) m.read_script(sc);
      for (auto& dc : m.dashboard_clients)
        if (dc.fd == fds[i].fd) m.read_dashboard(dc);
    }
    for (auto* conns : {&m.script_clients, &m.dashboard_clients})
      conns->erase(std::remove_if(conns->begin(), conns->end(), [](const auto& c) { return c.fd < 0; }), conns->end());
    if (m.drop) {
      m.drop = false;
      m.close_client();
    }
    if (m.client >= 0)
      for (const auto& t : m.pending_text) send_bytes(m.client, t);
    m.pending_text.clear();
    const auto now = clock::now();
    if (now >= next_tick) {
      m.tick();
      const auto step = std::chrono::nanoseconds(static_cast<int64_t>(step_s_ * 1e9));
      next_tick += step;
      // Stalled (a loaded machine): the missed steps are not run back to back, since a client cannot answer
      // between them and the program would see its commands go stale; the controller's clock falls behind
      // the wall clock instead.
      if (next_tick < now) next_tick = now + step;
      ticked_.notify_all();
    }
  }
}

RtdeSnapshot RtdeEmulator::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->snap;
}

bool RtdeEmulator::wait_for(const std::function<bool(const RtdeSnapshot&)>& pred, double timeout_s) const {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!pred(impl_->snap)) {
    if (ticked_.wait_until(lock, deadline) == std::cv_status::timeout) return pred(impl_->snap);
  }
  return true;
}

void RtdeEmulator::freeze_joints(const std::array<double, 6>& q, const std::array<double, 6>& qd,
                                 const std::array<double, 6>& current_A) {
  std::lock_guard<std::mutex> lock(mutex_);
  impl_->frozen = true;
  impl_->q = q;
  impl_->qd = qd;
  impl_->current = current_A;
}

void RtdeEmulator::inject_protective_stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  impl_->safety_mode = 3;
}

void RtdeEmulator::set_robot_mode(int32_t mode) {
  std::lock_guard<std::mutex> lock(mutex_);
  impl_->robot_mode = mode;
}

void RtdeEmulator::drop_connection() {
  std::lock_guard<std::mutex> lock(mutex_);
  impl_->drop = true;
}

void RtdeEmulator::pause_stream(bool paused) {
  std::lock_guard<std::mutex> lock(mutex_);
  impl_->stream_paused = paused;
}

void RtdeEmulator::send_text(uint8_t level, const std::string& message, const std::string& source) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<uint8_t> b;
  if (impl_->protocol >= 2) {
    b.push_back(static_cast<uint8_t>(message.size()));
    b.insert(b.end(), message.begin(), message.end());
    b.push_back(static_cast<uint8_t>(source.size()));
    b.insert(b.end(), source.begin(), source.end());
    b.push_back(level);
  } else {
    b.push_back(level);
    b.insert(b.end(), message.begin(), message.end());
  }
  impl_->pending_text.push_back(frame('M', b));
}

}  // namespace haptel::ur_rtde::emulator
