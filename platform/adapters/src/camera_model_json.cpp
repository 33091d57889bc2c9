// The camera-model JSON format (camera_model_json.hpp). yaml-cpp reads it (JSON is YAML's flow
// style, and yaml-cpp reports line numbers); writing is plain text.
#include "mer/platform/camera_model_json.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace mer::platform {

namespace {

struct Failure {
  int line = 0;
  std::string message;
};

int line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

[[noreturn]] void fail(const YAML::Node& node, const std::string& what) { throw Failure{line_of(node), what}; }

double number(const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar() || node.Tag() == "!") fail(node, "'" + key + "' must be a number");
  const std::string& text = node.Scalar();
  double v = 0.0;
  std::size_t used = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    fail(node, "'" + key + "' must be a number, not '" + text + "'");
  }
  if (used != text.size()) fail(node, "'" + key + "' must be a number, not '" + text + "'");
  if (!std::isfinite(v)) fail(node, "'" + key + "' must be finite");
  return v;
}

math::Vec3 vec3(const YAML::Node& map, const std::string& key) {
  const YAML::Node node = map[key];
  if (!node.IsSequence() || node.size() != 3) fail(node.IsDefined() ? node : map, "'" + key + "' must be a list of 3 numbers");
  return math::Vec3{number(node[0], key), number(node[1], key), number(node[2], key)};
}

int size(const YAML::Node& map, const std::string& key) {
  const YAML::Node node = map[key];
  const double v = number(node, key);
  if (v != std::floor(v) || v < 1.0 || v > 32767.0) fail(node, "'" + key + "' must be a whole number of pixels, 1 to 32767");
  return static_cast<int>(v);
}

CameraModel parse_node(const YAML::Node& root) {
  if (!root.IsMap()) fail(root, "a camera model must be a JSON object");
  const YAML::Node kind_node = root["model"];
  if (!kind_node.IsDefined()) fail(root, "missing key 'model' (CAHV, CAHVOR or CAHVORE)");
  if (!kind_node.IsScalar()) fail(kind_node, "'model' must be CAHV, CAHVOR or CAHVORE");
  const std::string& kind = kind_node.Scalar();
  std::set<std::string> allowed = {"model", "width", "height", "C", "A", "H", "V"};
  if (kind == "CAHVOR" || kind == "CAHVORE") allowed.insert({"O", "R"});
  if (kind == "CAHVORE") allowed.insert({"E", "linearity"});
  if (kind != "CAHV" && kind != "CAHVOR" && kind != "CAHVORE") {
    fail(kind_node, "unknown model '" + kind + "' (known: CAHV, CAHVOR, CAHVORE)");
  }
  for (const auto& entry : root) {
    const auto key = entry.first.as<std::string>();
    if (!allowed.contains(key)) {
      fail(entry.first, std::string("unknown key '").append(key).append("' for a ").append(kind).append(" model"));
    }
  }
  for (const std::string& key : allowed) {
    if (!root[key].IsDefined()) {
      fail(root, std::string("missing key '").append(key).append("' for a ").append(kind).append(" model"));
    }
  }
  CameraModel m;
  m.width_px = size(root, "width");
  m.height_px = size(root, "height");
  const math::Vec3 c = vec3(root, "C");
  const math::Vec3 a = vec3(root, "A");
  const math::Vec3 h = vec3(root, "H");
  const math::Vec3 v = vec3(root, "V");
  if (kind == "CAHV") {
    m.geometry = Cahv{c, a, h, v};
  } else if (kind == "CAHVOR") {
    m.geometry = Cahvor{c, a, h, v, vec3(root, "O"), vec3(root, "R")};
  } else {
    m.geometry = Cahvore{c, a, h, v, vec3(root, "O"), vec3(root, "R"), vec3(root, "E"),
                         number(root["linearity"], "linearity")};
  }
  if (auto ok = validate(m); !ok) fail(root, "not a usable camera model: " + std::string(name(ok.error())));
  return m;
}

std::string g17(double v) {
  std::array<char, 40> b{};
  std::snprintf(b.data(), b.size(), "%.17g", v);
  return b.data();
}

std::string list(const math::Vec3& v) {
  std::ostringstream out;
  out << "[" << g17(v.x()) << ", " << g17(v.y()) << ", " << g17(v.z()) << "]";
  return out.str();
}

}  // namespace

tl::expected<CameraModel, std::string> parse_camera_model(std::string_view text, std::string_view source) {
  const std::string where(source);
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    return parse_node(root);
  } catch (const Failure& f) {
    return tl::unexpected(where + ":" + std::to_string(f.line) + ": " + f.message);
  } catch (const YAML::Exception& e) {
    return tl::unexpected(where + ":" + std::to_string(e.mark.line >= 0 ? e.mark.line + 1 : 0) +
                          ": not valid JSON (" + e.msg + ")");
  }
}

tl::expected<CameraModel, std::string> load_camera_model(const std::string& path) {
  const std::ifstream in(path, std::ios::binary);
  if (!in) return tl::unexpected(path + ": cannot open the camera model file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_camera_model(text.str(), path);
}

std::string camera_model_json(const CameraModel& model) {
  std::ostringstream out;
  out << "{\n  \"model\": \"" << name(model.kind()) << "\",\n";
  out << "  \"width\": " << model.width_px << ", \"height\": " << model.height_px << ",\n";
  out << "  \"C\": " << list(model.c()) << ",\n  \"A\": " << list(model.a()) << ",\n";
  out << "  \"H\": " << list(model.h()) << ",\n  \"V\": " << list(model.v());
  if (const auto* m = std::get_if<Cahvor>(&model.geometry)) {
    out << ",\n  \"O\": " << list(m->o) << ",\n  \"R\": " << list(m->r);
  }
  if (const auto* m = std::get_if<Cahvore>(&model.geometry)) {
    out << ",\n  \"O\": " << list(m->o) << ",\n  \"R\": " << list(m->r) << ",\n  \"E\": " << list(m->e)
        << ",\n  \"linearity\": " << g17(m->linearity);
  }
  out << "\n}\n";
  return out.str();
}

}  // namespace mer::platform
