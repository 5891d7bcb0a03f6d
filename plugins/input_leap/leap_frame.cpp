#include "leap_frame.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "haptel/sdk/input_bounds.hpp"

namespace haptel::leap {
namespace {

using nlohmann::json;

std::string join(const std::string& parent, const char* key) { return parent.empty() ? key : parent + "." + key; }

const json& member(const json& obj, const std::string& parent, const char* key) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw FrameError(join(parent, key), "missing");
  return *it;
}

double finite_number(const json& v, const std::string& path) {
  if (!v.is_number()) throw FrameError(path, std::string("expected a number, got ") + v.type_name());
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw FrameError(path, "expected a finite number");
  return d;
}

int64_t integer(const json& v, const std::string& path) {
  if (v.is_number_integer()) return v.get<int64_t>();
  // Some bridges write integral values as floats (1.234e+09); accept them only if they are integral.
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && std::floor(d) == d && std::fabs(d) < 9.0e18) return static_cast<int64_t>(d);
  }
  throw FrameError(path, std::string("expected an integer, got ") + v.dump());
}

Eigen::Vector3d vector3(const json& obj, const std::string& parent, const char* key) {
  const std::string path = join(parent, key);
  const json& v = member(obj, parent, key);
  if (!v.is_array() || v.size() != 3) throw FrameError(path, "expected an array of 3 numbers, got " + v.dump());
  return {finite_number(v[0], path + "[0]"), finite_number(v[1], path + "[1]"), finite_number(v[2], path + "[2]")};
}

double optional_number(const json& obj, const std::string& parent, const char* key, double fallback) {
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return fallback;
  return finite_number(*it, join(parent, key));
}

LeapHand parse_hand(const json& h, const std::string& path) {
  if (!h.is_object()) throw FrameError(path, "expected an object");
  LeapHand hand;
  hand.id = integer(member(h, path, "id"), join(path, "id"));
  const json& type = member(h, path, "type");
  if (type == "right")
    hand.is_right = true;
  else if (type == "left")
    hand.is_right = false;
  else
    throw FrameError(join(path, "type"), "expected \"left\" or \"right\", got " + type.dump());
  hand.palm_position_D_mm = vector3(h, path, "palmPosition");
  hand.palm_normal_D = vector3(h, path, "palmNormal");
  hand.direction_D = vector3(h, path, "direction");
  hand.confidence = optional_number(h, path, "confidence", 1.0);
  hand.pinch_strength = optional_number(h, path, "pinchStrength", 0.0);
  return hand;
}

void attach_index_fingers(const json& frame, LeapFrame& out) {
  const auto it = frame.find("pointables");
  if (it == frame.end() || it->is_null()) return;
  if (!it->is_array()) throw FrameError("pointables", "expected an array");
  for (std::size_t i = 0; i < it->size(); ++i) {
    const json& p = (*it)[i];
    const std::string path = "pointables[" + std::to_string(i) + "]";
    if (!p.is_object()) throw FrameError(path, "expected an object");
    const auto type = p.find("type");
    if (type == p.end() || !type->is_number_integer() || type->get<int>() != 1) continue;  // index only
    const int64_t hand_id = integer(member(p, path, "handId"), join(path, "handId"));
    for (int k = 0; k < out.n_hands; ++k) {
      LeapHand& hand = out.hands[static_cast<std::size_t>(k)];
      if (hand.id != hand_id || hand.has_index) continue;
      // The distal phalanx is the bone from the dip joint to the bone tip (protocols.md §3.1).
      hand.index_dip_D_mm = vector3(p, path, "dipPosition");
      hand.index_btip_D_mm = vector3(p, path, "btipPosition");
      hand.has_index = true;
    }
  }
}

}  // namespace

ParsedMessage parse_message(std::string_view text) {
  json doc;
  try {
    sdk::check_json_nesting(text, "Leap message");  // the parser recurses per level: bound it first
    doc = json::parse(text.begin(), text.end());
  } catch (const sdk::InputBoundsError& e) {
    throw std::invalid_argument(e.what());
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based position where parsing stopped.
    throw std::invalid_argument("JSON syntax error at byte " + std::to_string(e.byte) + ": " + std::string(e.what()));
  }
  ParsedMessage msg;
  if (!doc.is_object()) throw FrameError("", "expected a JSON object, got " + std::string(doc.type_name()));
  if (doc.contains("event")) {
    msg.kind = MessageKind::Event;
    return msg;
  }
  if (!doc.contains("hands") && doc.contains("version")) {
    msg.kind = MessageKind::Version;
    msg.version = static_cast<int>(integer(doc["version"], "version"));
    const auto sv = doc.find("serviceVersion");
    if (sv != doc.end() && sv->is_string()) msg.service_version = sv->get<std::string>();
    return msg;
  }
  if (!doc.contains("hands")) return msg;  // Other: heartbeats, unknown messages

  msg.kind = MessageKind::Frame;
  LeapFrame& frame = msg.frame;
  frame.id = integer(member(doc, "", "id"), "id");
  frame.timestamp_us = integer(member(doc, "", "timestamp"), "timestamp");
  const json& hands = doc["hands"];
  if (!hands.is_array()) throw FrameError("hands", "expected an array");
  for (std::size_t i = 0; i < hands.size() && frame.n_hands < LeapFrame::kMaxHands; ++i)
    frame.hands[static_cast<std::size_t>(frame.n_hands++)] = parse_hand(hands[i], "hands[" + std::to_string(i) + "]");
  attach_index_fingers(doc, frame);
  return msg;
}

std::string to_v6_json(const LeapFrame& frame) {
  auto vec = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
  json hands = json::array(), pointables = json::array();
  for (int i = 0; i < frame.n_hands; ++i) {
    const LeapHand& h = frame.hands[static_cast<std::size_t>(i)];
    hands.push_back({{"id", h.id},
                     {"type", h.is_right ? "right" : "left"},
                     {"confidence", h.confidence},
                     {"pinchStrength", h.pinch_strength},
                     {"palmPosition", vec(h.palm_position_D_mm)},
                     {"palmNormal", vec(h.palm_normal_D)},
                     {"direction", vec(h.direction_D)}});
    if (h.has_index)
      pointables.push_back({{"id", h.id * 10 + 1},
                            {"handId", h.id},
                            {"type", 1},
                            {"dipPosition", vec(h.index_dip_D_mm)},
                            {"btipPosition", vec(h.index_btip_D_mm)}});
  }
  return json{{"id", frame.id}, {"timestamp", frame.timestamp_us}, {"hands", hands}, {"pointables", pointables}}.dump();
}

HandChoice parse_hand_choice(std::string_view text) {
  if (text == "right") return HandChoice::Right;
  if (text == "left") return HandChoice::Left;
  if (text == "first") return HandChoice::First;
  throw std::invalid_argument("expected right, left or first, got '" + std::string(text) + "'");
}

const LeapHand* select_hand(const LeapFrame& frame, HandChoice choice) {
  for (int i = 0; i < frame.n_hands; ++i) {
    const LeapHand& h = frame.hands[static_cast<std::size_t>(i)];
    if (choice == HandChoice::First || (choice == HandChoice::Right) == h.is_right) return &h;
  }
  return nullptr;
}

}  // namespace haptel::leap
