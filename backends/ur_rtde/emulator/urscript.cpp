#include "urscript.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace haptel::ur_rtde::emulator {

namespace {

constexpr int kStatementsPerStep = 100000;  // a loop that never waits for the controller is an error

struct Value {
  enum Kind { kNum, kBool, kStr, kList } kind = kNum;
  double num = 0;
  bool is_int = false;
  std::string str;
  std::vector<double> list;
};

struct Expr {
  enum Kind { kLiteral, kName, kList, kCall, kUnary, kBinary } kind = kLiteral;
  Value literal;
  std::string name;  // name, called function or operator
  std::vector<std::shared_ptr<Expr>> args;
  int column = 0;
};
using ExprP = std::shared_ptr<Expr>;

struct Stmt {
  enum Kind { kAssign, kExpr, kWhile, kIf, kHalt, kUnsupported } kind = kExpr;
  int line = 0, column = 1;
  std::string name;  // assigned variable, or what is not simulated
  ExprP expr;        // value, call or loop condition
  std::vector<Stmt> body;
  std::vector<std::pair<ExprP, std::vector<Stmt>>> branches;  // if/elif/else (else: no condition)
};

struct Failure {
  UrScriptError e;
};

[[noreturn]] void fail(int line, int column, const std::string& text) { throw Failure{{line, column, text}}; }

// ---- expressions
struct Tok {
  enum Kind { kNum, kName, kStr, kOp, kEnd } kind = kEnd;
  std::string s;
  double v = 0;
  bool is_int = false;
  int column = 0;
};

class ExprParser {
 public:
  ExprParser(const std::string& text, int line, int first_column, const std::string& raw) : line_(line), raw_(raw) {
    tokenize(text, first_column);
  }
  ExprP parse_all() {
    ExprP e = parse_or();
    if (peek().kind != Tok::kEnd) syntax();
    return e;
  }

 private:
  [[noreturn]] void syntax() const { fail(line_, peek().column, syntax_error_text(line_, raw_)); }
  void tokenize(const std::string& t, int first_column) {
    std::size_t i = 0;
    while (i < t.size()) {
      const char c = t[i];
      const int col = first_column + static_cast<int>(i);
      if (c == ' ' || c == '\t') {
        ++i;
      } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                 (c == '.' && i + 1 < t.size() && std::isdigit(static_cast<unsigned char>(t[i + 1])))) {
        std::size_t j = i;
        while (j < t.size() && (std::isdigit(static_cast<unsigned char>(t[j])) || t[j] == '.' || t[j] == 'e' ||
                                t[j] == 'E' || ((t[j] == '-' || t[j] == '+') && (t[j - 1] == 'e' || t[j - 1] == 'E'))))
          ++j;
        const std::string n = t.substr(i, j - i);
        toks_.push_back(
            {Tok::kNum, n, std::strtod(n.c_str(), nullptr), n.find_first_of(".eE") == std::string::npos, col});
        i = j;
      } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        std::size_t j = i;
        while (j < t.size() && (std::isalnum(static_cast<unsigned char>(t[j])) || t[j] == '_')) ++j;
        toks_.push_back({Tok::kName, t.substr(i, j - i), 0, false, col});
        i = j;
      } else if (c == '"') {
        const std::size_t j = t.find('"', i + 1);
        if (j == std::string::npos) fail(line_, col, syntax_error_text(line_, raw_));
        toks_.push_back({Tok::kStr, t.substr(i + 1, j - i - 1), 0, false, col});
        i = j + 1;
      } else {
        const std::string two = t.substr(i, 2);
        const bool pair = two == "==" || two == "!=" || two == "<=" || two == ">=";
        const std::string op = pair ? two : std::string(1, c);
        if (std::string("+-*/%()[],<>").find(c) == std::string::npos && !pair)
          fail(line_, col, syntax_error_text(line_, raw_));
        toks_.push_back({Tok::kOp, op, 0, false, col});
        i += op.size();
      }
    }
    toks_.push_back({Tok::kEnd, "", 0, false, first_column + static_cast<int>(t.size())});
  }
  const Tok& peek() const { return toks_[at_]; }
  bool accept(const std::string& op) {
    if ((peek().kind == Tok::kOp || peek().kind == Tok::kName) && peek().s == op) {
      ++at_;
      return true;
    }
    return false;
  }
  void expect(const std::string& op) {
    if (!accept(op)) syntax();
  }
  ExprP binary(const std::string& op, ExprP a, ExprP b, int column) {
    auto e = std::make_shared<Expr>();
    e->kind = Expr::kBinary;
    e->name = op;
    e->args = {std::move(a), std::move(b)};
    e->column = column;
    return e;
  }
  ExprP parse_or() {
    ExprP e = parse_and();
    while (peek().kind == Tok::kName && peek().s == "or") {
      const int col = toks_[at_++].column;
      e = binary("or", e, parse_and(), col);
    }
    return e;
  }
  ExprP parse_and() {
    ExprP e = parse_not();
    while (peek().kind == Tok::kName && peek().s == "and") {
      const int col = toks_[at_++].column;
      e = binary("and", e, parse_not(), col);
    }
    return e;
  }
  ExprP parse_not() {
    if (peek().kind == Tok::kName && peek().s == "not") {
      auto e = std::make_shared<Expr>();
      e->kind = Expr::kUnary;
      e->name = "not";
      e->column = toks_[at_++].column;
      e->args = {parse_not()};
      return e;
    }
    return parse_compare();
  }
  ExprP parse_compare() {
    ExprP e = parse_sum();
    for (const char* op : {"==", "!=", "<=", ">=", "<", ">"})
      if (peek().kind == Tok::kOp && peek().s == op) {
        const int col = toks_[at_++].column;
        return binary(op, e, parse_sum(), col);
      }
    return e;
  }
  ExprP parse_sum() {
    ExprP e = parse_product();
    while (peek().kind == Tok::kOp && (peek().s == "+" || peek().s == "-")) {
      const Tok& t = toks_[at_++];
      e = binary(t.s, e, parse_product(), t.column);
    }
    return e;
  }
  ExprP parse_product() {
    ExprP e = parse_unary();
    while (peek().kind == Tok::kOp && (peek().s == "*" || peek().s == "/" || peek().s == "%")) {
      const Tok& t = toks_[at_++];
      e = binary(t.s, e, parse_unary(), t.column);
    }
    return e;
  }
  ExprP parse_unary() {
    if (peek().kind == Tok::kOp && peek().s == "-") {
      auto e = std::make_shared<Expr>();
      e->kind = Expr::kUnary;
      e->name = "-";
      e->column = toks_[at_++].column;
      e->args = {parse_unary()};
      return e;
    }
    return parse_primary();
  }
  ExprP parse_primary() {
    const Tok t = peek();
    auto e = std::make_shared<Expr>();
    e->column = t.column;
    if (t.kind == Tok::kNum) {
      ++at_;
      e->literal.num = t.v;
      e->literal.is_int = t.is_int;
      return e;
    }
    if (t.kind == Tok::kStr) {
      ++at_;
      e->literal.kind = Value::kStr;
      e->literal.str = t.s;
      return e;
    }
    if (accept("(")) {
      ExprP inner = parse_or();
      expect(")");
      return inner;
    }
    if (accept("[")) {
      e->kind = Expr::kList;
      if (!accept("]")) {
        do e->args.push_back(parse_or());
        while (accept(","));
        expect("]");
      }
      return e;
    }
    if (t.kind != Tok::kName) syntax();
    ++at_;
    if (t.s == "True" || t.s == "False") {
      e->literal.kind = Value::kBool;
      e->literal.num = t.s == "True";
      return e;
    }
    e->name = t.s;
    if (!accept("(")) {
      e->kind = Expr::kName;
      return e;
    }
    e->kind = Expr::kCall;
    if (!accept(")")) {
      do e->args.push_back(parse_or());
      while (accept(","));
      expect(")");
    }
    return e;
  }

  std::vector<Tok> toks_;
  std::size_t at_ = 0;
  int line_;
  std::string raw_;
};

// ---- statements
struct Line {
  int number = 0, indent = 0;
  std::string code, raw;
};

std::string first_word(const std::string& code) { return code.substr(0, code.find_first_of(" (:=")); }

// The '=' of an assignment: at depth 0, outside strings, not part of ==, !=, <=, >=.
std::size_t assignment_at(const std::string& c) {
  int depth = 0;
  bool quoted = false;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const char ch = c[i];
    if (ch == '"') quoted = !quoted;
    if (quoted) continue;
    if (ch == '(' || ch == '[') ++depth;
    if (ch == ')' || ch == ']') --depth;
    if (ch == '=' && depth == 0 && (i + 1 >= c.size() || c[i + 1] != '=') &&
        (i == 0 || std::string("=!<>").find(c[i - 1]) == std::string::npos))
      return i;
  }
  return std::string::npos;
}

class BlockParser {
 public:
  explicit BlockParser(std::vector<Line> lines) : lines_(std::move(lines)) {}
  // Statements up to a line starting with end / elif / else (left for the caller).
  std::vector<Stmt> block() {
    std::vector<Stmt> out;
    while (at_ < lines_.size()) {
      const Line& l = lines_[at_];
      const std::string w = first_word(l.code);
      if (w == "end" || w == "elif" || w == "else") return out;
      ++at_;
      out.push_back(statement(l, w));
    }
    return out;
  }
  bool at_end(const std::string& word) const { return at_ < lines_.size() && first_word(lines_[at_].code) == word; }
  const Line* current() const { return at_ < lines_.size() ? &lines_[at_] : nullptr; }
  void next() { ++at_; }

 private:
  [[noreturn]] static void syntax(const Line& l) { fail(l.number, 0, syntax_error_text(l.number, l.raw)); }
  static ExprP expression(const Line& l, const std::string& text, std::size_t offset) {
    return ExprParser(text, l.number, l.indent + 1 + static_cast<int>(offset), l.raw).parse_all();
  }
  static std::string header(const Line& l, const std::string& word) {
    if (l.code.back() != ':') syntax(l);
    return l.code.substr(word.size(), l.code.size() - word.size() - 1);
  }
  void close(const Line& opener) {
    if (!at_end("end")) syntax(at_ < lines_.size() ? lines_[at_] : opener);
    ++at_;
  }
  Stmt statement(const Line& l, const std::string& w) {
    Stmt s;
    s.line = l.number;
    s.column = l.indent + 1;
    if (w == "halt" && l.code == "halt") {
      s.kind = Stmt::kHalt;
    } else if (w == "while") {
      s.kind = Stmt::kWhile;
      s.expr = expression(l, header(l, w), w.size());
      s.body = block();
      close(l);
    } else if (w == "if") {
      s.kind = Stmt::kIf;
      s.branches.emplace_back(expression(l, header(l, w), w.size()), block());
      while (const Line* c = current()) {
        const std::string cw = first_word(c->code);
        if (cw == "elif") {
          next();
          s.branches.emplace_back(expression(*c, header(*c, cw), cw.size()), block());
        } else if (cw == "else") {
          if (c->code != "else:") syntax(*c);
          next();
          s.branches.emplace_back(nullptr, block());
        } else {
          break;
        }
      }
      close(l);
    } else if (w == "def" || w == "thread" || w == "for" || w == "sec") {
      s.kind = Stmt::kUnsupported;  // its body is skipped; reaching it is the error
      s.name = w + " blocks";
      block();
      close(l);
    } else if (w == "return" || w == "run" || w == "join" || w == "kill" || w == "break" || w == "continue") {
      s.kind = Stmt::kUnsupported;
      s.name = w;
    } else {
      std::string code = l.code;
      std::size_t offset = 0;
      for (const char* scope : {"global ", "local "})
        if (code.rfind(scope, 0) == 0) {
          offset = std::string(scope).size();
          code = code.substr(offset);
        }
      if (const std::size_t eq = assignment_at(code); eq != std::string::npos) {
        s.kind = Stmt::kAssign;
        s.name = code.substr(0, code.find_last_not_of(' ', eq - 1) + 1);
        if (s.name.empty() || !std::all_of(s.name.begin(), s.name.end(), [](char c) {
              return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
            }))
          syntax(l);
        s.expr = expression(l, code.substr(eq + 1), offset + eq + 1);
      } else {
        s.kind = Stmt::kExpr;
        s.expr = expression(l, code, offset);
        if (s.expr->kind != Expr::kCall) syntax(l);
      }
    }
    return s;
  }

  std::vector<Line> lines_;
  std::size_t at_ = 0;
};

std::string format_value(const Value& v) {
  char b[64];
  switch (v.kind) {
    case Value::kStr:
      return v.str;
    case Value::kBool:
      return v.num != 0 ? "True" : "False";
    case Value::kList: {
      std::string s = "[";
      for (std::size_t i = 0; i < v.list.size(); ++i) {
        std::snprintf(b, sizeof b, "%.6g", v.list[i]);
        s += (i ? ", " : "") + std::string(b);
      }
      return s + "]";
    }
    default:
      std::snprintf(b, sizeof b, v.is_int ? "%.0f" : "%.6g", v.num);
      return b;
  }
}

}  // namespace

struct UrScriptProgram::Impl {
  std::vector<Stmt> body;
  struct Frame {
    const std::vector<Stmt>* body;
    std::size_t pc;
    const Stmt* loop;  // re-checked at the end of the body; nullptr for an if branch
  };
  std::vector<Frame> frames;
  std::map<std::string, Value> vars;
  int wait_steps = 0;
  bool wait_rest = false, yield = false;
  double dt = 0.008;
  UrScriptError error;
  Status status = Status::kRunning;
  int line = 0;  // of the statement running

  static bool truthy(const Value& v, int line, int column) {
    if (v.kind == Value::kNum || v.kind == Value::kBool) return v.num != 0;
    fail(line, column, "Type error: a condition must be a boolean or a number");
  }
  Value eval(const Expr& e, UrScriptHost& host) {
    switch (e.kind) {
      case Expr::kLiteral:
        return e.literal;
      case Expr::kName: {
        const auto it = vars.find(e.name);
        if (it == vars.end()) fail(line, e.column, "compile_error_name_not_found:" + e.name + ":");
        return it->second;
      }
      case Expr::kList: {
        Value v;
        v.kind = Value::kList;
        for (const auto& a : e.args) v.list.push_back(number(eval(*a, host), a->column));
        return v;
      }
      case Expr::kUnary: {
        const Value a = eval(*e.args[0], host);
        Value v;
        if (e.name == "not") {
          v.kind = Value::kBool;
          v.num = truthy(a, line, e.column) ? 0 : 1;
        } else {
          v.num = -number(a, e.column);
          v.is_int = a.is_int;
        }
        return v;
      }
      case Expr::kBinary:
        return binary(e, host);
      case Expr::kCall:
        return call(e, host);
    }
    return {};
  }
  double number(const Value& v, int column) const {
    if (v.kind != Value::kNum) fail(line, column, "Type error: expected a number, got " + format_value(v));
    return v.num;
  }
  Value binary(const Expr& e, UrScriptHost& host) {
    const std::string& op = e.name;
    Value v;
    if (op == "and" || op == "or") {
      v.kind = Value::kBool;
      const bool a = truthy(eval(*e.args[0], host), line, e.column);
      if (op == "and" && !a) return v;
      if (op == "or" && a) return v.num = 1, v;
      v.num = truthy(eval(*e.args[1], host), line, e.column);
      return v;
    }
    const Value a = eval(*e.args[0], host), b = eval(*e.args[1], host);
    if (op == "==" || op == "!=") {
      const bool same = a.kind == Value::kStr || b.kind == Value::kStr
                            ? a.kind == b.kind && a.str == b.str
                            : (a.kind == Value::kList || b.kind == Value::kList ? a.list == b.list && a.kind == b.kind
                                                                                : a.num == b.num);
      v.kind = Value::kBool;
      v.num = (op == "==") == same;
      return v;
    }
    const double x = number(a, e.args[0]->column), y = number(b, e.args[1]->column);
    v.is_int = a.is_int && b.is_int;
    if (op == "<" || op == ">" || op == "<=" || op == ">=") {
      v.kind = Value::kBool;
      v.num = op == "<" ? x < y : op == ">" ? x > y : op == "<=" ? x <= y : x >= y;
    } else if (op == "+") {
      v.num = x + y;
    } else if (op == "-") {
      v.num = x - y;
    } else if (op == "*") {
      v.num = x * y;
    } else {
      if (y == 0) fail(line, e.column, "Division by zero");
      v.num = op == "/" ? (v.is_int ? std::trunc(x / y) : x / y) : std::fmod(x, y);
    }
    return v;
  }
  int register_index(const Value& v, int column) const {
    const double n = number(v, column);
    if (n != std::floor(n) || n < 0 || n > 47)
      fail(line, column, "Register index " + format_value(v) + " out of range 0..47");
    return static_cast<int>(n);
  }
  void arity(const Expr& e, std::size_t lo, std::size_t hi) const {
    if (e.args.size() < lo || e.args.size() > hi)
      fail(line, e.column, "Wrong number of arguments to " + e.name + ": " + std::to_string(e.args.size()));
  }
  Value call(const Expr& e, UrScriptHost& host) {
    std::vector<Value> a;
    for (const auto& x : e.args) a.push_back(eval(*x, host));
    auto col = [&](std::size_t i) { return e.args[i]->column; };
    Value r;
    const std::string& f = e.name;
    if (f == "read_input_integer_register") {
      arity(e, 1, 1);
      r.num = host.read_input_int(register_index(a[0], col(0)));
      r.is_int = true;
    } else if (f == "read_input_float_register") {
      arity(e, 1, 1);
      r.num = host.read_input_float(register_index(a[0], col(0)));
    } else if (f == "write_output_integer_register") {
      arity(e, 2, 2);
      host.write_output_int(register_index(a[0], col(0)), static_cast<int32_t>(std::lround(number(a[1], col(1)))));
    } else if (f == "write_output_float_register") {
      arity(e, 2, 2);
      host.write_output_float(register_index(a[0], col(0)), number(a[1], col(1)));
    } else if (f == "speedj") {
      arity(e, 2, 3);
      if (a[0].kind != Value::kList || a[0].list.size() != 6)
        fail(line, col(0), "speedj: expected a list of 6 joint speeds, got " + format_value(a[0]));
      std::array<double, 6> qd{};
      for (std::size_t i = 0; i < 6; ++i) qd[i] = a[0].list[i];
      host.speedj(qd, number(a[1], col(1)));
      const double t = a.size() > 2 ? number(a[2], col(2)) : dt;
      wait_steps = std::max(1, static_cast<int>(std::lround(t / dt)));
      yield = true;
    } else if (f == "stopj") {
      arity(e, 1, 1);
      host.stopj(number(a[0], col(0)));
      wait_rest = true;
      yield = true;
    } else if (f == "sync") {
      arity(e, 0, 0);
      wait_steps = 1;
      yield = true;
    } else if (f == "sleep") {
      arity(e, 1, 1);
      wait_steps = std::max(1, static_cast<int>(std::lround(number(a[0], col(0)) / dt)));
      yield = true;
    } else if (f == "textmsg") {
      arity(e, 1, 2);
      host.textmsg(format_value(a[0]) + (a.size() > 1 ? format_value(a[1]) : ""));
    } else if (f == "rtde_set_watchdog") {
      arity(e, 2, 3);
      if (a[0].kind != Value::kStr) fail(line, col(0), "rtde_set_watchdog: expected the variable's name as a string");
      host.rtde_set_watchdog(a[0].str, number(a[1], col(1)), a.size() > 2 ? format_value(a[2]) : "ignore");
    } else if (f == "get_steptime") {
      arity(e, 0, 0);
      r.num = dt;
    } else if (f == "abs") {
      arity(e, 1, 1);
      r.num = std::fabs(number(a[0], col(0)));
      r.is_int = a[0].is_int;
    } else if (f == "norm") {
      arity(e, 1, 1);
      if (a[0].kind == Value::kList) {
        for (double x : a[0].list) r.num += x * x;
        r.num = std::sqrt(r.num);
      } else {
        r.num = std::fabs(number(a[0], col(0)));
      }
    } else {
      fail(line, e.column, "haptel_emulator_not_simulated:" + f + ":");
    }
    return r;
  }

  void run(UrScriptHost& host) {
    for (int budget = 0; budget < kStatementsPerStep; ++budget) {
      if (frames.empty()) {
        status = Status::kEnded;
        return;
      }
      Frame& top = frames.back();
      if (top.pc >= top.body->size()) {
        const Stmt* loop = top.loop;
        if (loop != nullptr && (line = loop->line, truthy(eval(*loop->expr, host), line, loop->column)))
          top.pc = 0;
        else
          frames.pop_back();
        continue;
      }
      const Stmt& s = (*top.body)[top.pc++];
      line = s.line;
      switch (s.kind) {
        case Stmt::kAssign:
          vars[s.name] = eval(*s.expr, host);
          break;
        case Stmt::kExpr:
          eval(*s.expr, host);
          if (yield) {
            yield = false;
            return;
          }
          break;
        case Stmt::kWhile:
          if (truthy(eval(*s.expr, host), line, s.column)) frames.push_back({&s.body, 0, &s});
          break;
        case Stmt::kIf:
          for (const auto& [cond, body] : s.branches)
            if (!cond || truthy(eval(*cond, host), line, s.column)) {
              frames.push_back({&body, 0, nullptr});
              break;
            }
          break;
        case Stmt::kHalt:
          frames.clear();
          status = Status::kEnded;
          return;
        case Stmt::kUnsupported:
          fail(s.line, s.column, "haptel_emulator_not_simulated:" + s.name + ":");
      }
    }
    fail(line, 0,
         "haptel_emulator: more than " + std::to_string(kStatementsPerStep) +
             " statements in one controller step (a loop that never waits, e.g. without sync())");
  }
};

std::unique_ptr<UrScriptProgram> UrScriptProgram::parse(const std::string& text, UrScriptError* error) {
  std::vector<Line> lines;
  std::istringstream in(text);
  std::string raw;
  for (int n = 1; std::getline(in, raw); ++n) {
    const std::string code = strip_comment(raw);
    const std::size_t a = code.find_first_not_of(" \t\r");
    if (a == std::string::npos) continue;
    const std::size_t b = code.find_last_not_of(" \t\r");
    lines.push_back({n, static_cast<int>(a), code.substr(a, b - a + 1), raw});
  }
  try {
    if (lines.empty() || !(lines.front().code.rfind("def ", 0) == 0 || lines.front().code.rfind("sec ", 0) == 0) ||
        lines.front().code.back() != ':')
      fail(1, 0, syntax_error_text(1, lines.empty() ? std::string() : lines.front().raw));
    const Line def = lines.front();
    BlockParser p(std::vector<Line>(lines.begin() + 1, lines.end()));
    auto impl = std::make_unique<Impl>();
    impl->body = p.block();
    if (!p.at_end("end")) fail(def.number, 0, syntax_error_text(def.number, def.raw));
    p.next();
    if (const Line* extra = p.current()) fail(extra->number, 0, syntax_error_text(extra->number, extra->raw));
    impl->frames.push_back({&impl->body, 0, nullptr});
    return std::unique_ptr<UrScriptProgram>(new UrScriptProgram(std::move(impl)));
  } catch (const Failure& f) {
    if (error) *error = f.e;
    return nullptr;
  }
}

UrScriptProgram::UrScriptProgram(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UrScriptProgram::~UrScriptProgram() = default;

UrScriptProgram::Status UrScriptProgram::step(UrScriptHost& host, double dt) {
  Impl& m = *impl_;
  if (m.status != Status::kRunning) return m.status;
  m.dt = dt;
  if (m.wait_steps > 0 && --m.wait_steps > 0) return m.status;
  if (m.wait_rest) {
    if (!host.at_rest()) return m.status;
    m.wait_rest = false;
  }
  try {
    m.run(host);
  } catch (const Failure& f) {
    m.error = f.e;
    m.status = Status::kFailed;
  }
  return m.status;
}

const UrScriptError& UrScriptProgram::error() const { return impl_->error; }

std::string strip_comment(const std::string& line) {
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') quoted = !quoted;
    if (line[i] == '#' && !quoted) return line.substr(0, i);
  }
  return line;
}

}  // namespace haptel::ur_rtde::emulator
