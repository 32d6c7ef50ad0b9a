#include "sim/robots/articulated_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>

#include "algorithms/contracts.hpp"
#include "sim/data_files.hpp"
#include "sim/text_tokens.hpp"

namespace evo::sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;


// A field a directive accepts: its key and how many values follow it.
struct FieldSpec {
  const char* key;
  std::size_t arity;
  bool required;
};

// One directive's tokens with the line they came from, for messages.
class Line {
 public:
  Line(const std::string& source, int number, std::vector<std::string> tokens)
      : source_(&source), number_(number), tokens_(std::move(tokens)) {}

  const std::string& directive() const { return tokens_[0]; }
  std::size_t size() const { return tokens_.size(); }
  const std::string& token(std::size_t index) const { return tokens_[index]; }

  // Names the directive's object in later messages ("hinge left_knee").
  void set_label(const std::string& name) { label_ = tokens_[0] + " " + name; }

  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidInput(*source_ + ":" + std::to_string(number_) + ": " +
                       (label_.empty() ? tokens_[0] : label_) + ": " + what);
  }

  // Requires token `index` (the object's name or another positional word).
  const std::string& word(std::size_t index, const char* what) const {
    if (index >= tokens_.size()) fail(std::string("missing ") + what);
    return tokens_[index];
  }

  // Reads `key values...` pairs from token `first` on; every key must be in `specs`.
  void read_fields(std::size_t first, const std::vector<FieldSpec>& specs) {
    std::size_t i = first;
    while (i < tokens_.size()) {
      const std::string& key = tokens_[i];
      const auto spec = std::find_if(specs.begin(), specs.end(),
                                     [&](const FieldSpec& s) { return key == s.key; });
      if (spec == specs.end()) {
        std::string expected;
        for (const FieldSpec& s : specs)
          expected += (expected.empty() ? "" : ", ") + std::string(s.key);
        fail("unknown field '" + key + "' (expected " + expected + ")");
      }
      if (fields_.count(key) != 0) fail("field '" + key + "' is given twice");
      std::size_t given = 0;
      while (given < spec->arity && i + 1 + given < tokens_.size() &&
             !is_key(tokens_[i + 1 + given], specs)) {
        ++given;
      }
      if (given != spec->arity) {
        fail("field '" + key + "' expects " + std::to_string(spec->arity) + " value" +
             (spec->arity == 1 ? "" : "s") + ", got " + std::to_string(given));
      }
      fields_[key] = i + 1;
      i += spec->arity + 1;
    }
    for (const FieldSpec& s : specs) {
      if (s.required && fields_.count(s.key) == 0)
        fail(std::string("missing field '") + s.key + "'");
    }
  }

  bool has(const char* key) const { return fields_.count(key) != 0; }

  // The field's `index`-th value as a word.
  const std::string& value(const char* key, std::size_t index = 0) const {
    return tokens_[fields_.at(key) + index];
  }

  double number(const char* key, std::size_t index = 0) const {
    return parse_number(fields_.at(key) + index, key);
  }

  double positive(const char* key, std::size_t index = 0) const {
    const double result = number(key, index);
    if (!(result > 0.0)) {
      fail(std::string(key) + " '" + value(key, index) + "' must be positive");
    }
    return result;
  }

  Vec3 vec3(const char* key) const { return {number(key, 0), number(key, 1), number(key, 2)}; }

  Vec3 unit(const char* key) const {
    const Vec3 v = vec3(key);
    const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(norm > 1e-12)) fail(std::string(key) + " must not be the zero vector");
    return {v[0] / norm, v[1] / norm, v[2] / norm};
  }

  static constexpr double kMaxMagnitude = 1e5;

  double parse_number(std::size_t index, const std::string& field) const {
    const std::string& text = tokens_[index];
    const std::optional<double> number = sim::parse_number(text);
    if (!number) fail(field + " '" + text + "' is not a number");
    const double result = *number;
    // Metres, kilograms, degrees, degrees per second and newton metres of a robot: anything
    // beyond 1e5 is a typo, and ODE does not survive such values.
    if (std::abs(result) > kMaxMagnitude) {
      fail(field + " '" + text + "' is out of range (at most 100000 in magnitude)");
    }
    return result;
  }

 private:
  static bool is_key(const std::string& token, const std::vector<FieldSpec>& specs) {
    return std::any_of(specs.begin(), specs.end(),
                       [&](const FieldSpec& s) { return token == s.key; });
  }

  const std::string* source_;
  int number_{0};
  std::vector<std::string> tokens_;
  std::string label_;
  std::map<std::string, std::size_t> fields_;  // key -> index of its first value
};

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Half extents of a part along the world axes in the start pose.
Vec3 half_extent(const ArticulatedModel& model, std::size_t part) {
  const Vec3& size = model.part_size[part];
  if (model.part_shape[part] == PartShape::kBox) {
    return {0.5 * size[0], 0.5 * size[1], 0.5 * size[2]};
  }
  Vec3 half{size[0], size[0], size[0]};
  half[static_cast<std::size_t>(model.part_axis[part])] += 0.5 * size[1];
  return half;
}

// Looks up a link by name for `line`'s field `what`.
int link_for(const ArticulatedModel& model, const Line& line, const std::string& name,
             const char* what) {
  const int link = model.find_link(name);
  if (link < 0) line.fail(std::string(what) + " '" + name + "' is not a declared link");
  return link;
}

// Angle limits in degrees -> radians, checked: lo < hi within [-180, 180] (ODE's stops).
std::pair<double, double> read_limits(const Line& line, const char* key) {
  const double lo = line.number(key, 0);
  const double hi = line.number(key, 1);
  if (!(lo < hi))
    line.fail(std::string(key) + ": lower " + line.value(key, 0) + " must be below upper " +
              line.value(key, 1));
  if (lo < -180.0 || hi > 180.0)
    line.fail(std::string(key) + " must lie within [-180, 180] degrees");
  if (lo > 0.0 || hi < 0.0) {
    line.fail(std::string(key) + " must include 0 (the start pose's angle)");
  }
  return {lo * kDegree, hi * kDegree};
}

void add_dof(ArticulatedModel& model, const std::string& name, int joint, int axis,
             std::pair<double, double> limits, double speed_degrees, double torque) {
  model.dof_name.push_back(name);
  model.dof_joint.push_back(joint);
  model.dof_axis.push_back(axis);
  model.dof_lower_limit.push_back(limits.first);
  model.dof_upper_limit.push_back(limits.second);
  model.dof_speed.push_back(speed_degrees * kDegree);
  model.dof_max_torque.push_back(torque);
}

// Parts and point masses -> link masses and centres; checks every link has a part.
void compute_links(ArticulatedModel& model) {
  const std::size_t links = model.num_links();
  model.link_mass.assign(links, 0.0);
  std::vector<Vec3> moment(links, Vec3{0.0, 0.0, 0.0});
  std::vector<int> parts(links, 0);
  auto add = [&](int link, double mass, const Vec3& at) {
    const auto l = static_cast<std::size_t>(link);
    model.link_mass[l] += mass;
    for (std::size_t k = 0; k < 3; ++k) moment[l][k] += mass * at[k];
  };
  for (std::size_t p = 0; p < model.num_parts(); ++p) {
    add(model.part_link[p], model.part_mass[p], model.part_center[p]);
    ++parts[static_cast<std::size_t>(model.part_link[p])];
  }
  for (std::size_t m = 0; m < model.num_point_masses(); ++m) {
    add(model.point_mass_link[m], model.point_mass_mass[m], model.point_mass_position[m]);
  }
  model.link_center.assign(links, Vec3{0.0, 0.0, 0.0});
  for (std::size_t l = 0; l < links; ++l) {
    if (parts[l] == 0) {
      throw InvalidInput(model.source + ": link " + model.link_name[l] +
                         " has no box or capsule part");
    }
    for (std::size_t k = 0; k < 3; ++k) model.link_center[l][k] = moment[l][k] / model.link_mass[l];
  }
}

// The joints must connect all links into one tree (ODE handles loops, but a loop or a
// loose link in a model file is a mistake).
void check_tree(const ArticulatedModel& model) {
  const std::size_t links = model.num_links();
  std::vector<int> root(links);
  for (std::size_t l = 0; l < links; ++l) root[l] = static_cast<int>(l);
  auto find = [&](int l) {
    while (root[static_cast<std::size_t>(l)] != l) l = root[static_cast<std::size_t>(l)];
    return l;
  };
  for (std::size_t j = 0; j < model.num_joints(); ++j) {
    const int a = find(model.joint_parent[j]);
    const int b = find(model.joint_child[j]);
    if (a == b) {
      throw InvalidInput(model.source + ": joint " + model.joint_name[j] +
                         " closes a loop (the joints must form a tree over the links)");
    }
    root[static_cast<std::size_t>(a)] = b;
  }
  for (std::size_t l = 1; l < links; ++l) {
    if (find(static_cast<int>(l)) != find(0)) {
      throw InvalidInput(model.source + ": link " + model.link_name[l] +
                         " is not connected to link " + model.link_name[0] + " by joints");
    }
  }
}

// Lowest point -> z = 0, midpoint of the feet -> x = y = 0.
void place_on_floor(ArticulatedModel& model) {
  double bottom = model.part_bottom(0);
  for (std::size_t p = 1; p < model.num_parts(); ++p)
    bottom = std::min(bottom, model.part_bottom(p));
  const Vec3& left = model.link_center[static_cast<std::size_t>(model.foot_link[0])];
  const Vec3& right = model.link_center[static_cast<std::size_t>(model.foot_link[1])];
  const Vec3 shift{-0.5 * (left[0] + right[0]), -0.5 * (left[1] + right[1]), -bottom};
  auto move = [&](Vec3& v) {
    for (std::size_t k = 0; k < 3; ++k) v[k] += shift[k];
  };
  for (Vec3& v : model.link_center) move(v);
  for (Vec3& v : model.part_center) move(v);
  for (Vec3& v : model.point_mass_position) move(v);
  for (Vec3& v : model.joint_anchor) move(v);
  move(model.imu_position);
  move(model.head_position);
}

}  // namespace

double ArticulatedModel::total_mass() const {
  double sum = 0.0;
  for (const double mass : link_mass) sum += mass;
  return sum;
}

double ArticulatedModel::part_bottom(std::size_t part) const {
  return part_center[part][2] - half_extent(*this, part)[2];
}

double ArticulatedModel::part_top(std::size_t part) const {
  return part_center[part][2] + half_extent(*this, part)[2];
}

double ArticulatedModel::height() const {
  double top = 0.0;
  for (std::size_t p = 0; p < num_parts(); ++p) top = std::max(top, part_top(p));
  return top;
}

int ArticulatedModel::find_link(std::string_view wanted) const {
  const auto it = std::find(link_name.begin(), link_name.end(), wanted);
  return it == link_name.end() ? -1 : static_cast<int>(it - link_name.begin());
}

int ArticulatedModel::find_joint(std::string_view wanted) const {
  const auto it = std::find(joint_name.begin(), joint_name.end(), wanted);
  return it == joint_name.end() ? -1 : static_cast<int>(it - joint_name.begin());
}

int ArticulatedModel::find_dof(std::string_view wanted) const {
  const auto it = std::find(dof_name.begin(), dof_name.end(), wanted);
  return it == dof_name.end() ? -1 : static_cast<int>(it - dof_name.begin());
}

ArticulatedModel parse_articulated_model(std::string_view text, const std::string& source) {
  ArticulatedModel model;
  model.source = source;
  bool have_imu = false;
  bool have_head = false;
  bool have_forward = false;
  bool have_fall = false;
  std::vector<std::string> names;  // parts, point masses and joints
  std::vector<std::string> link_names;
  int line_number = 0;
  std::vector<std::string> tokens;
  for (DataLines lines(text); lines.next(line_number, tokens);) {
    if (tokens.empty()) {
      continue;
    }
    Line line(source, line_number, std::move(tokens));
    const std::string& directive = line.directive();
    // Directives that create a named object: the name comes first and must be new.
    const bool named = directive == "link" || directive == "box" || directive == "capsule" ||
                       directive == "point_mass" || directive == "hinge" ||
                       directive == "universal";
    std::string object;
    if (named) {
      object = line.word(1, "name");
      line.set_label(object);
      // Links have their own names; parts, point masses and joints share one namespace.
      std::vector<std::string>& used = directive == "link" ? link_names : names;
      if (std::find(used.begin(), used.end(), object) != used.end()) {
        line.fail("the name '" + object + "' is used twice");
      }
      used.push_back(object);
    }
    if (directive == "name") {
      if (line.size() != 2) line.fail("expected one word");
      model.name = line.token(1);
    } else if (directive == "forward") {
      if (have_forward) line.fail("given twice");
      line.read_fields(0, {{"forward", 3, true}});
      Vec3 axis = line.vec3("forward");
      if (std::abs(axis[2]) > 1e-9)
        line.fail("the forward axis must lie in the floor plane (z = 0)");
      axis = line.unit("forward");
      model.forward = axis;
      have_forward = true;
    } else if (directive == "link") {
      if (line.size() != 2) line.fail("expected only a name");
      model.link_name.push_back(object);
    } else if (directive == "box" || directive == "capsule") {
      const bool box = directive == "box";
      if (box) {
        line.read_fields(
            2, {{"link", 1, true}, {"size", 3, true}, {"mass", 1, true}, {"at", 3, true}});
      } else {
        line.read_fields(2, {{"link", 1, true},
                             {"axis", 1, true},
                             {"radius", 1, true},
                             {"length", 1, true},
                             {"mass", 1, true},
                             {"at", 3, true}});
      }
      model.part_name.push_back(object);
      model.part_link.push_back(link_for(model, line, line.value("link"), "link"));
      model.part_shape.push_back(box ? PartShape::kBox : PartShape::kCapsule);
      if (box) {
        model.part_size.push_back(
            {line.positive("size", 0), line.positive("size", 1), line.positive("size", 2)});
        model.part_axis.push_back(2);
      } else {
        const std::string& axis = line.value("axis");
        if (axis != "x" && axis != "y" && axis != "z") {
          line.fail("axis '" + axis + "' must be x, y or z");
        }
        const double length = line.number("length");
        if (length < 0.0) line.fail("length '" + line.value("length") + "' must not be negative");
        model.part_size.push_back({line.positive("radius"), length, 0.0});
        model.part_axis.push_back(axis[0] - 'x');
      }
      model.part_mass.push_back(line.positive("mass"));
      model.part_center.push_back(line.vec3("at"));
    } else if (directive == "point_mass") {
      line.read_fields(2, {{"link", 1, true}, {"mass", 1, true}, {"at", 3, true}});
      model.point_mass_name.push_back(object);
      model.point_mass_link.push_back(link_for(model, line, line.value("link"), "link"));
      model.point_mass_mass.push_back(line.positive("mass"));
      model.point_mass_position.push_back(line.vec3("at"));
    } else if (directive == "hinge" || directive == "universal") {
      const bool hinge = directive == "hinge";
      if (hinge) {
        line.read_fields(2, {{"parent", 1, true},
                             {"child", 1, true},
                             {"anchor", 3, true},
                             {"axis", 3, true},
                             {"limits", 2, true},
                             {"speed", 1, true},
                             {"torque", 1, true}});
      } else {
        line.read_fields(2, {{"parent", 1, true},
                             {"child", 1, true},
                             {"anchor", 3, true},
                             {"axis1", 3, true},
                             {"axis2", 3, true},
                             {"limits1", 2, true},
                             {"limits2", 2, true},
                             {"speed1", 1, true},
                             {"speed2", 1, true},
                             {"torque1", 1, true},
                             {"torque2", 1, true}});
      }
      const int parent = link_for(model, line, line.value("parent"), "parent");
      const int child = link_for(model, line, line.value("child"), "child");
      if (parent == child) line.fail("parent and child are the same link");
      const int joint = static_cast<int>(model.num_joints());
      model.joint_name.push_back(object);
      model.joint_type.push_back(hinge ? JointType::kHinge : JointType::kUniversal);
      model.joint_parent.push_back(parent);
      model.joint_child.push_back(child);
      model.joint_anchor.push_back(line.vec3("anchor"));
      model.joint_first_dof.push_back(static_cast<int>(model.num_dofs()));
      if (hinge) {
        model.joint_axis1.push_back(line.unit("axis"));
        model.joint_axis2.push_back({0.0, 0.0, 0.0});
        add_dof(model, object, joint, 0, read_limits(line, "limits"), line.positive("speed"),
                line.positive("torque"));
      } else {
        const Vec3 axis1 = line.unit("axis1");
        const Vec3 axis2 = line.unit("axis2");
        if (std::abs(dot(axis1, axis2)) > 1e-6) line.fail("axis1 and axis2 must be perpendicular");
        model.joint_axis1.push_back(axis1);
        model.joint_axis2.push_back(axis2);
        add_dof(model, object + ".1", joint, 0, read_limits(line, "limits1"),
                line.positive("speed1"), line.positive("torque1"));
        add_dof(model, object + ".2", joint, 1, read_limits(line, "limits2"),
                line.positive("speed2"), line.positive("torque2"));
      }
    } else if (directive == "imu") {
      if (have_imu) line.fail("given twice");
      const int link = link_for(model, line, line.word(1, "link"), "link");
      line.read_fields(2, {{"at", 3, false}});
      model.imu_link = link;
      // Without `at`, the link's centre of mass (known once every part is read).
      model.imu_position = line.has("at") ? line.vec3("at") : Vec3{NAN, NAN, NAN};
      have_imu = true;
    } else if (directive == "head") {
      if (have_head) line.fail("given twice");
      model.head_link = link_for(model, line, line.word(1, "link"), "link");
      line.read_fields(2, {{"at", 3, true}});
      model.head_position = line.vec3("at");
      have_head = true;
    } else if (directive == "torso") {
      if (model.torso_link >= 0) line.fail("given twice");
      if (line.size() != 2) line.fail("expected one link");
      model.torso_link = link_for(model, line, line.token(1), "link");
    } else if (directive == "foot") {
      const std::string& side = line.word(1, "side (left or right)");
      if (side != "left" && side != "right") line.fail("side '" + side + "' must be left or right");
      const std::size_t index = side == "left" ? 0 : 1;
      if (model.foot_link[index] >= 0) line.fail(side + " foot given twice");
      model.foot_link[index] = link_for(model, line, line.word(2, "link"), "link");
      model.link_may_touch_floor.resize(model.num_links(), false);
      for (std::size_t i = 2; i < line.size(); ++i) {
        model.link_may_touch_floor[static_cast<std::size_t>(
            link_for(model, line, line.token(i), "link"))] = true;
      }
    } else if (directive == "fall_height_fraction") {
      if (have_fall) line.fail("given twice");
      line.read_fields(0, {{"fall_height_fraction", 1, true}});
      const double fraction = line.number("fall_height_fraction");
      if (!(fraction > 0.0 && fraction < 1.0)) {
        line.fail("'" + line.value("fall_height_fraction") + "' must lie in (0, 1)");
      }
      model.fall_height_fraction = fraction;
      have_fall = true;
    } else {
      line.fail(
          "unknown directive (expected name, forward, link, box, capsule, point_mass, hinge, "
          "universal, imu, head, torso, foot or fall_height_fraction)");
    }
  }
  auto missing = [&](const std::string& what) { throw InvalidInput(source + ": " + what); };
  if (model.num_links() == 0) missing("no links (add 'link <name>' and its parts)");
  if (model.foot_link[0] < 0 || model.foot_link[1] < 0) {
    missing("both feet are needed (add 'foot left <link>' and 'foot right <link>')");
  }
  if (!have_head) missing("no head site (add 'head <link> at <x> <y> <z>')");
  if (!have_imu) missing("no IMU (add 'imu <link>')");
  if (model.torso_link < 0) missing("no torso (add 'torso <link>')");
  if (model.num_joints() + 1 != model.num_links()) {
    missing(std::to_string(model.num_links()) + " links need " +
            std::to_string(model.num_links() - 1) + " joints to form a tree, found " +
            std::to_string(model.num_joints()));
  }
  model.link_may_touch_floor.resize(model.num_links(), false);
  compute_links(model);
  check_tree(model);
  if (std::isnan(model.imu_position[0])) {
    model.imu_position = model.link_center[static_cast<std::size_t>(model.imu_link)];
  }
  place_on_floor(model);
  if (!(model.head_position[2] > 0.0)) missing("the head site must be above the floor");
  return model;
}

ArticulatedModel load_articulated_model(const std::string& name) {
  const std::string path = find_data_file(name, "model file");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InvalidInput(path + ": cannot open the model file");
  std::ostringstream text;
  text << file.rdbuf();
  return parse_articulated_model(text.str(), path);
}

}  // namespace evo::sim
