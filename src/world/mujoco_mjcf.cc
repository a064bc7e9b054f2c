// Generates the MJCF of the field (see world/mujoco_mjcf.h and docs/real.md).
#include "cvarl/world/mujoco_mjcf.h"

#include <cmath>
#include <sstream>
#include <string>

#include "cvarl/world/corner_fillets.h"

namespace cvarl::world {
namespace {

constexpr double kGravity = 9.81;

// Colours of the parts the spec does not colour. Chosen far in hue or
// saturation from ball orange, goal yellow and the robot markers: the floor
// is a desaturated green, walls and net light grey (brighter, even in the
// ambient light alone, than a dark grey robot body lit fully).
constexpr std::array<double, 3> kFloorColour = {0.30, 0.42, 0.32};
constexpr std::array<double, 3> kWallColour = {0.85, 0.85, 0.85};
constexpr std::array<double, 3> kNetColour = {0.8, 0.8, 0.8};
constexpr std::array<double, 3> kWheelColour = {0.08, 0.08, 0.08};

// Collision bits: 1 = floor contact (wheels, ball), 2 = bodies (walls,
// robots, ball). Wheels touch only the floor and the ball.
constexpr const char* kFloorBits = "contype=\"1\" conaffinity=\"1\"";
// Walls, nets and robot bodies take precedence in their contacts (priority)
// with little friction (RealSpec::wall_friction, 0.1): the simulation's
// walls and robots have none, and a ball that grips a wall loses the speed
// the bounce gives it (MujocoPhysics::bounce).
std::string wall_bits() {
  std::ostringstream s;
  s.precision(6);
  s << "contype=\"2\" conaffinity=\"2\" priority=\"1\" ";
  s << "friction=\"" << RealSpec::wall_friction << " 0.005 0.0001\"";
  return s.str();
}
constexpr const char* kBallBits = "contype=\"3\" conaffinity=\"3\"";
constexpr const char* kWheelBits = "contype=\"1\" conaffinity=\"0\"";
constexpr const char* kVisualOnly = "contype=\"0\" conaffinity=\"0\"";

std::string rgb(const std::array<double, 3>& c) {
  std::ostringstream s;
  s << c[0] << " " << c[1] << " " << c[2] << " 1";
  return s.str();
}

class Writer {
 public:
  Writer() { out_.precision(6); }
  std::ostringstream& out() { return out_; }
  // A box geom given by its centre and half sizes.
  void box(const std::string& name, double x, double y, double z, double hx, double hy, double hz,
           const std::string& material, const std::string& bits, const std::string& extra = "") {
    out_ << "    <geom name=\"" << name << "\" type=\"box\" pos=\"" << x << " " << y << " " << z
         << "\" size=\"" << hx << " " << hy << " " << hz << "\" material=\"" << material << "\" "
         << bits << extra << "/>\n";
  }

 private:
  std::ostringstream out_;
};

void write_assets(Writer& w, const WorldSpec& spec) {
  auto& o = w.out();
  // Low specular reflection everywhere: highlights would whiten the colours
  // that the segmentation looks for.
  auto mat = [&](const std::string& name, const std::array<double, 3>& c) {
    o << "    <material name=\"" << name << "\" rgba=\"" << rgb(c)
      << "\" specular=\"0.05\" shininess=\"0.1\" reflectance=\"0\"/>\n";
  };
  o << "  <asset>\n";
  mat("floor", kFloorColour);
  // Walls and net glow a little (emission): even their faces in shadow stay
  // brighter than a dark grey robot body in full light.
  o << "    <material name=\"wall\" rgba=\"" << rgb(kWallColour)
    << "\" specular=\"0.05\" shininess=\"0.1\" reflectance=\"0\" emission=\"0.4\"/>\n";
  o << "    <material name=\"net\" rgba=\"" << rgb(kNetColour)
    << "\" specular=\"0.05\" shininess=\"0.1\" reflectance=\"0\" emission=\"0.4\"/>\n";
  mat("wheel", kWheelColour);
  mat("goal", spec.goal.colour);
  mat("ball", spec.ball.colour);
  for (size_t i = 0; i < spec.robots.size(); ++i) {
    const RobotSpec& r = spec.robots[i];
    const std::string p = robot_prefix(i);
    mat(p + "_body", r.colour);
    mat(p + "_front", r.marker_front);
    mat(p + "_back", r.marker_back);
  }
  o << "  </asset>\n";
}

// [world.field] corner_fillet: a wall plate across each corner, its inner
// face on the fillet's line (world/corner_fillets.h) and wall_thickness
// thick behind it; its ends reach into the two walls. Named
// "wall_fillet_*", so MujocoPhysics treats it as a wall (bounce, robots at
// a wall).
void write_fillets(Writer& w, const WorldSpec& spec, const std::string& wb, double wh) {
  const double c = spec.field.corner_fillet;
  if (c <= 0) return;
  w.out() << "    <!-- corner fillets: 45-degree walls with legs of " << c << " m -->\n";
  const double t = kWallThickness / 2;
  for (const CornerFillet& f : corner_fillets(spec.field)) {
    // The plate's centre: t behind the middle of the fillet's face.
    const double cx = f.mx + f.ux * t;
    const double cy = f.my + f.uy * t;
    std::ostringstream e;
    e.precision(6);
    e << " euler=\"0 0 " << std::atan2(f.uy, f.ux) << "\"";
    const std::string name =
        std::string("wall_fillet_") + (f.sx > 0 ? "px" : "nx") + (f.sy > 0 ? "py" : "ny");
    w.box(name, cx, cy, wh, t, f.half_length, wh, "wall", wb, e.str());
  }
}

void write_field(Writer& w, const WorldSpec& spec, const RealSpec& real) {
  const std::string wb = wall_bits();
  const double hl = spec.field.length / 2, hw = spec.field.width / 2;
  const double t = kWallThickness / 2, wh = real.wall_height / 2;
  const double gw = spec.goal.width / 2, gh = spec.goal.height, gd = spec.goal.depth;
  auto& o = w.out();
  o << "    <!-- the carpet: one large plane; the field is the walled part -->\n";
  o << "    <geom name=\"floor\" type=\"plane\" size=\"" << hl + 6 << " " << hw + 6
    << " 5\" material=\"floor\" " << kFloorBits << "/>\n";
  o << "    <!-- walls outside the field rectangle; the goal wall has the mouth -->\n";
  w.box("wall_back", -hl - t, 0, wh, t, hw + 2 * t, wh, "wall", wb);
  w.box("wall_left", 0, hw + t, wh, hl, t, wh, "wall", wb);
  w.box("wall_right", 0, -hw - t, wh, hl, t, wh, "wall", wb);
  // From the goal post (|y| = goal.width / 2) to the outer corner.
  const double half = (hw + 2 * t - gw) / 2;
  if (gw < hw) {
    w.box("wall_goal_left", hl + t, gw + half, wh, t, half, wh, "wall", wb);
    w.box("wall_goal_right", hl + t, -gw - half, wh, t, half, wh, "wall", wb);
  }
  write_fillets(w, spec, wb, wh);
  o << "    <!-- the goal: a flat yellow rectangle whose front face lies in the wall\n"
       "         plane x = +length/2 (what the cameras see; visual only, so the ball\n"
       "         passes it) and a grey net box of depth goal.depth behind it -->\n";
  w.box("goal_panel", hl + 0.002, 0, gh / 2, 0.002, gw, gh / 2, "goal", kVisualOnly);
  w.box("goal_side_left", hl + gd / 2, gw + t, gh / 2, gd / 2, t, gh / 2, "net", wb);
  w.box("goal_side_right", hl + gd / 2, -gw - t, gh / 2, gd / 2, t, gh / 2, "net", wb);
  w.box("goal_back", hl + gd + t, 0, gh / 2, t, gw + 2 * t, gh / 2, "net", wb);
}

void write_ball(Writer& w, const WorldSpec& spec, const RealSpec& real) {
  const double decel = real.ball(spec.ball).deceleration;
  const double r = spec.ball.radius;
  auto& o = w.out();
  o << "    <!-- the ball: free joint; condim 6 gives rolling friction, set so that a\n"
       "         rolling ball decelerates at real.ball_deceleration -->\n";
  o << "    <body name=\"ball\" pos=\"0 0 " << r << "\">\n";
  o << "      <freejoint name=\"ball\"/>\n";
  o << "      <geom name=\"ball\" type=\"sphere\" size=\"" << r << "\" mass=\"" << real.ball_mass
    << "\" material=\"ball\" condim=\"6\" friction=\"0.8 0.002 " << rolling_friction_for(decel, r)
    << "\" solref=\"0.01 0.3\" " << kBallBits << "/>\n";
  o << "    </body>\n";
}

void write_robot(Writer& w, const WorldSpec& spec, const RealSpec& real, int i) {
  const std::string wb = wall_bits();
  const RobotSpec& r = spec.robots[i];
  const std::string p = robot_prefix(i);
  const double hl = r.length / 2, hwid = r.width / 2;
  const double rw = kWheelRadius;
  // The box reaches almost to the floor (the wheels turn inside it), so the
  // cameras see the same silhouette as the analytic camera's body box.
  const double body_bottom = 0.01;
  const double body_top = r.height - kMarkerHeight;
  const double hb = (body_top - body_bottom) / 2;
  const double mz = body_top + kMarkerHeight / 2;
  const double steer_range = r.steer_limit + 0.5;
  auto& o = w.out();
  o << "    <!-- robot " << i << " (" << r.name
    << "): chassis on planar slide joints plus a\n"
       "         vertical slide (it rests on its wheels but never tips), 4-wheel\n"
       "         opposite-phase steering, all wheels driven -->\n";
  o << "    <body name=\"" << p << "\" pos=\"0 0 0\">\n";
  o << "      <joint name=\"" << p << "_x\" type=\"slide\" axis=\"1 0 0\"/>\n";
  o << "      <joint name=\"" << p << "_y\" type=\"slide\" axis=\"0 1 0\"/>\n";
  o << "      <joint name=\"" << p << "_z\" type=\"slide\" axis=\"0 0 1\"/>\n";
  o << "      <joint name=\"" << p << "_yaw\" type=\"hinge\" axis=\"0 0 1\"/>\n";
  w.box(p + "_body", 0, 0, body_bottom + hb, hl, hwid, hb, p + "_body", wb,
        " mass=\"3\" solref=\"0.01 0.3\"");
  o << "      <!-- two-colour marker: raised blocks on the front and back halves -->\n";
  w.box(p + "_marker_front", hl / 2, 0, mz, hl / 2, hwid, kMarkerHeight / 2, p + "_front", wb,
        " mass=\"0.05\"");
  w.box(p + "_marker_back", -hl / 2, 0, mz, hl / 2, hwid, kMarkerHeight / 2, p + "_back", wb,
        " mass=\"0.05\"");
  // Without roll the image's right axis is -y and its up axis (sin t, 0, cos t):
  // the optical axis (cos t, 0, -sin t) looks along +x pitched down by t. Roll
  // turns both about the optical axis (+: the right side up). (+ 0.0: no "-0".)
  const MountedCamera cam = real.camera(spec.camera, i);
  const double ct = std::cos(cam.tilt), st = std::sin(cam.tilt);
  const double cr = std::cos(cam.roll), sr = std::sin(cam.roll);
  const double right[3] = {sr * st + 0.0, -cr + 0.0, sr * ct + 0.0};
  const double up[3] = {cr * st + 0.0, sr + 0.0, cr * ct + 0.0};
  o << "      <!-- camera as mounted on this robot (real.camera_*): tilt " << cam.tilt << ", roll "
    << cam.roll << ",\n           hfov " << cam.hfov
    << " (fovy from it and the render aspect); user = lens offset\n"
       "           (principal point right of centre, fraction of the width) -->\n";
  o << "      <camera name=\"" << p << "_cam\" pos=\"" << cam.forward << " 0 " << cam.mount_height
    << "\" xyaxes=\"" << right[0] << " " << right[1] << " " << right[2] << " " << up[0] << " "
    << up[1] << " " << up[2] << "\" fovy=\""
    << fovy_degrees(cam.hfov, real.render_width, real.render_height) << "\" user=\""
    << cam.lens_offset + 0.0 << "\"/>\n";
  const double track = hwid - rw - 0.01;
  for (int k = 0; k < 4; ++k) {
    const double x = (k < 2 ? 1 : -1) * r.wheelbase / 2;
    const double y = (k % 2 == 0 ? 1 : -1) * track;
    const std::string wn = p + "_" + kWheelNames[k];
    o << "      <body name=\"" << wn << "_steer\" pos=\"" << x << " " << y << " " << rw << "\">\n";
    o << "        <joint name=\"" << p << "_steer_" << kWheelNames[k]
      << "\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" range=\"" << -steer_range << " "
      << steer_range << "\" armature=\"0.01\" damping=\"0.2\"/>\n";
    o << "        <geom type=\"cylinder\" size=\"0.01 0.005\" mass=\"0.05\" material=\"wheel\" "
      << kVisualOnly << "/>\n";
    o << "        <body name=\"" << wn << "\">\n";
    o << "          <joint name=\"" << p << "_roll_" << kWheelNames[k]
      << "\" type=\"hinge\" axis=\"0 1 0\" armature=\"0.005\" damping=\"0.001\"/>\n";
    o << "          <geom name=\"" << wn << "\" type=\"sphere\" size=\"" << rw
      << "\" mass=\"0.2\" material=\"wheel\" friction=\"1.2 0.005 0.0001\" " << kWheelBits
      << "/>\n";
    o << "        </body>\n";
    o << "      </body>\n";
  }
  o << "    </body>\n";
}

void write_actuators(Writer& w, const WorldSpec& spec) {
  auto& o = w.out();
  o << "  <actuator>\n";
  for (size_t i = 0; i < spec.robots.size(); ++i) {
    const std::string p = robot_prefix(i);
    for (const char* wn : kWheelNames) {
      o << "    <position name=\"" << p << "_steer_" << wn << "\" joint=\"" << p << "_steer_" << wn
        << "\" kp=\"20\"/>\n";
    }
    for (const char* wn : kWheelNames) {
      o << "    <velocity name=\"" << p << "_drive_" << wn << "\" joint=\"" << p << "_roll_" << wn
        << "\" kv=\"0.15\" forcelimited=\"true\" forcerange=\"-0.5 0.5\"/>\n";
    }
  }
  o << "  </actuator>\n";
}

}  // namespace

double rolling_friction_for(double deceleration, double radius) {
  return deceleration * radius * 7.0 / (5.0 * kGravity);
}

double fovy_degrees(double hfov, int width, int height) {
  const double fovy = 2.0 * std::atan(std::tan(hfov / 2.0) * height / static_cast<double>(width));
  return fovy * 180.0 / M_PI;
}

std::string field_mjcf(const WorldSpec& spec, const RealSpec& real) {
  Writer w;
  auto& o = w.out();
  const double hl = real.headlight, amb = real.ambient, top = real.top_light;
  o << "<!-- generated by cvarl (src/world/mujoco_mjcf.cc) from the world spec -->\n";
  o << "<mujoco model=\"cvarl_field\">\n";
  o << "  <compiler angle=\"radian\"/>\n";
  o << "  <option timestep=\"" << real.timestep << "\" integrator=\"Euler\" cone=\"elliptic\"/>\n";
  o << "  <size nconmax=\"200\" njmax=\"600\" nuser_cam=\"1\"/>\n";
  o << "  <visual>\n";
  o << "    <!-- no MSAA, no shadows: 3-10x faster on llvmpipe; coarse sphere and box\n         "
       "tessellation: 2x faster again, the ball outline within 0.3 px -->\n";
  o << "    <quality offsamples=\"0\" shadowsize=\"0\" numslices=\"20\" numstacks=\"10\" "
       "numquads=\"1\"/>\n";
  o << "    <global offwidth=\"" << real.render_width << "\" offheight=\"" << real.render_height
    << "\"/>\n";
  o << "    <!-- nominal light sums to at most 1 so that colours do not clip -->\n";
  o << "    <headlight ambient=\"" << 0.2 * amb << " " << 0.2 * amb << " " << 0.2 * amb
    << "\" diffuse=\"" << 0.3 * hl << " " << 0.3 * hl << " " << 0.3 * hl
    << "\" specular=\"0 0 0\" active=\"1\"/>\n";
  o << "  </visual>\n";
  write_assets(w, spec);
  o << "  <worldbody>\n";
  o << "    <light name=\"top\" directional=\"true\" castshadow=\"false\" pos=\"0 0 6\" "
       "dir=\"0.2 0.1 -1\" diffuse=\""
    << 0.4 * top << " " << 0.4 * top << " " << 0.4 * top << "\" ambient=\"" << 0.1 * amb << " "
    << 0.1 * amb << " " << 0.1 * amb << "\" specular=\"0 0 0\"/>\n";
  write_field(w, spec, real);
  write_ball(w, spec, real);
  for (size_t i = 0; i < spec.robots.size(); ++i) write_robot(w, spec, real, static_cast<int>(i));
  o << "  </worldbody>\n";
  write_actuators(w, spec);
  o << "</mujoco>\n";
  return o.str();
}

}  // namespace cvarl::world
