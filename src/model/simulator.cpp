#include "model/simulator.hpp"

#include <cstring>
#include <sstream>
#include <stdexcept>

#include <mujoco/mujoco.h>

namespace ctap {

namespace {

// MuJoCo reports errors through a C callback; keep the message and raise it from C++ afterwards
// (no exception crosses MuJoCo's C frames).
thread_local std::string g_mujoco_error;
void on_mujoco_error(const char* msg) {
  g_mujoco_error = msg;
}
void on_mujoco_warning(const char* msg) {
  if (g_mujoco_error.empty()) g_mujoco_error = std::string("warning: ") + msg;
}
void install_handlers() {
  mju_user_error = on_mujoco_error;
  mju_user_warning = on_mujoco_warning;
}
void raise_pending(const char* where) {
  if (g_mujoco_error.empty()) return;
  const std::string msg = g_mujoco_error;
  g_mujoco_error.clear();
  throw std::runtime_error(std::string("MuJoCo error in ") + where + ": " + msg);
}

std::string v3(const Vec3& v) {
  std::ostringstream os;
  os.precision(17);
  os << v.x() << " " << v.y() << " " << v.z();
  return os.str();
}

}  // namespace

std::string build_mjcf(const Scenario& s, const SimOptions& options) {
  const RobotParams& r = s.robot;
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"ctap\">\n"
    << "  <option timestep=\"" << options.timestep << "\" gravity=\"0 0 " << -r.gravity
    << "\" integrator=\"Euler\"/>\n"
    << "  <visual><global offwidth=\"1280\" offheight=\"960\"/></visual>\n"
    << "  <asset>\n"
    << "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\".85 .87 .9\" "
       "rgb2=\".75 .77 .8\" width=\"300\" height=\"300\"/>\n"
    << "    <material name=\"grid\" texture=\"grid\" texrepeat=\"10 10\"/>\n"
    << "    <texture type=\"skybox\" builtin=\"gradient\" rgb1=\".75 .85 .95\" rgb2=\"1 1 1\" "
       "width=\"64\" height=\"64\"/>\n";
  for (size_t o = 0; o < s.obstacles.size(); ++o) {
    const Obstacle& ob = s.obstacles[o];
    if (ob.is_cuboid()) continue;
    x << "    <mesh name=\"obstacle" << o << "\" vertex=\"";
    for (const Vec3& v : ob.mesh_vertices()) x << v3(v - ob.bottom_center()) << " ";
    x << "\"/>\n";
  }
  x << "  </asset>\n  <worldbody>\n"
    << "    <light pos=\"0 0 6\" dir=\"0 0 -1\" directional=\"true\"/>\n"
    << "    <geom name=\"floor\" type=\"plane\" size=\"3 3 0.1\" material=\"grid\" contype=\"0\" "
       "conaffinity=\"0\"/>\n";
  for (int j = 0; j < r.n_ground(); ++j)
    x << "    <site name=\"winch" << j << "\" pos=\"" << v3(r.ground_anchors[j])
      << "\" size=\"0.05\" rgba=\".2 .2 .2 1\"/>\n";
  for (size_t o = 0; o < s.obstacles.size(); ++o) {
    const Obstacle& ob = s.obstacles[o];
    x << "    <body name=\"obstacle" << o << "\" mocap=\"true\" pos=\"" << v3(ob.bottom_center())
      << "\">\n";
    if (ob.is_cuboid())
      x << "      <geom type=\"box\" pos=\"0 0 " << 0.5 * ob.size().z() << "\" size=\""
        << v3(0.5 * ob.size()) << "\" rgba=\".75 .45 .35 1\" contype=\"0\" conaffinity=\"0\"/>\n";
    else
      x << "      <geom type=\"mesh\" mesh=\"obstacle" << o
        << "\" rgba=\".75 .45 .35 1\" contype=\"0\" conaffinity=\"0\"/>\n";
    x << "    </body>\n";
  }
  for (int i = 0; i < r.n_aerial(); ++i)
    x << "    <body name=\"uav" << i << "\" mocap=\"true\" pos=\"" << v3(s.start_aerial[i])
      << "\">\n      <geom type=\"cylinder\" size=\"" << r.physical.uav
      << " 0.02\" rgba=\".2 .4 .8 1\" "
      << "contype=\"0\" conaffinity=\"0\"/>\n      <site name=\"uav" << i
      << "\" size=\"0.01\"/>\n    </body>\n";
  x << "    <body name=\"platform\" pos=\"" << v3(s.start) << "\">\n"
    << "      <joint name=\"platform\" type=\"free\" damping=\"" << options.platform_damping
    << "\"/>\n"
    << "      <geom type=\"sphere\" size=\"" << r.physical.platform << "\" mass=\""
    << r.platform_mass << "\" rgba=\".9 .7 .1 1\" contype=\"0\" conaffinity=\"0\"/>\n"
    << "      <site name=\"platform\" size=\"0.01\"/>\n    </body>\n  </worldbody>\n  <tendon>\n";
  auto tendon = [&](const std::string& name, const std::string& anchor, double length) {
    x << "    <spatial name=\"" << name << "\" limited=\"true\" range=\"0 " << length
      << "\" solreflimit=\"" << options.cable_timeconst << " 1\" solimplimit=\"0.95 0.99 0.001\" "
      << "width=\"" << r.physical.cable << "\" rgba=\".1 .1 .1 1\">\n      <site site=\"" << anchor
      << "\"/>\n      <site site=\"platform\"/>\n    </spatial>\n";
  };
  for (int i = 0; i < r.n_aerial(); ++i)
    tendon("aerial" + std::to_string(i), "uav" + std::to_string(i), r.aerial_cable_lengths[i]);
  const auto l0 = winch_lengths(r, s.start);
  for (int j = 0; j < r.n_ground(); ++j)
    tendon("ground" + std::to_string(j), "winch" + std::to_string(j), l0[j]);
  x << "  </tendon>\n  <sensor>\n";
  for (int i = 0; i < r.n_aerial(); ++i)
    x << "    <tendonlimitfrc tendon=\"aerial" << i << "\"/>\n";
  for (int j = 0; j < r.n_ground(); ++j)
    x << "    <tendonlimitfrc tendon=\"ground" << j << "\"/>\n";
  x << "  </sensor>\n</mujoco>\n";
  return x.str();
}

struct Simulator::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<double> winch;  // commanded winch lengths
  std::vector<Vec3> aerial;   // commanded UAV positions
  std::vector<Vec3> aerial_vel;
  std::vector<double> winch_rate;
  ~Impl() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

Simulator::Simulator(const Scenario& scenario, const SimOptions& options)
    : scenario_(scenario), options_(options), impl_(std::make_unique<Impl>()) {
  install_handlers();
  mjcf_ = build_mjcf(scenario, options);
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: on the heap
  mj_defaultVFS(vfs.get());
  const int size = static_cast<int>(mjcf_.size());
  if (mj_makeEmptyFileVFS(vfs.get(), "ctap.xml", size) != 0)
    throw std::runtime_error("MuJoCo: cannot create the in-memory model file");
  const int idx = mj_findFileVFS(vfs.get(), "ctap.xml");
  std::memcpy(vfs->filedata[idx], mjcf_.data(), mjcf_.size());
  char error[1000] = "";
  impl_->m = mj_loadXML("ctap.xml", vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  raise_pending("mj_loadXML");
  if (!impl_->m) throw std::runtime_error(std::string("MuJoCo could not load the model: ") + error);
  impl_->d = mj_makeData(impl_->m);
  reset();
}

Simulator::~Simulator() = default;

int Simulator::warnings() const {
  int n = 0;
  for (int w = 0; w < mjNWARNING; ++w) n += impl_->d->warning[w].number;
  return n;
}

void Simulator::reset() {
  Impl& im = *impl_;
  mj_resetData(im.m, im.d);
  im.aerial = scenario_.start_aerial;
  im.aerial_vel.assign(scenario_.robot.n_aerial(), Vec3::Zero());
  im.winch = winch_lengths(scenario_.robot, scenario_.start);
  im.winch_rate.assign(scenario_.robot.n_ground(), 0.0);
  for (int i = 0; i < 3; ++i) im.d->qpos[i] = scenario_.start[i];
  set_actuators(im.aerial, im.winch);
  state_.time = 0.0;
  settle(1.0);
  im.d->time = 0.0;
  read_state();
}

void Simulator::set_actuators(const std::vector<Vec3>& aerial,
                              const std::vector<double>& winch_lengths) {
  Impl& im = *impl_;
  im.aerial = aerial;
  im.winch = winch_lengths;
  const int na = scenario_.robot.n_aerial();
  const int nobs = static_cast<int>(scenario_.obstacles.size());
  for (int i = 0; i < na; ++i)
    for (int c = 0; c < 3; ++c) im.d->mocap_pos[3 * (nobs + i) + c] = aerial[i][c];
  for (int j = 0; j < scenario_.robot.n_ground(); ++j)
    im.m->tendon_range[2 * (na + j) + 1] = winch_lengths[j];
}

void Simulator::settle(double seconds) {
  Impl& im = *impl_;
  const int n = static_cast<int>(seconds / options_.timestep + 0.5);
  for (int k = 0; k < n; ++k) mj_step(im.m, im.d);
  raise_pending("mj_step");
  read_state();
}

void Simulator::step(const std::vector<Vec3>& uav_velocity, const std::vector<double>& winch_rate,
                     double dt) {
  Impl& im = *impl_;
  const RobotParams& r = scenario_.robot;
  if (dt <= 0) dt = r.control_period;
  const int na = r.n_aerial(), ng = r.n_ground();
  const bool failed = im.d->time >= options_.failure_time;
  for (int i = 0; i < na; ++i) {
    Vec3 v = uav_velocity.at(i);
    if (v.norm() > r.max_speed_aerial) v *= r.max_speed_aerial / v.norm();
    if (failed && options_.failed_actuator == i) v.setZero();
    im.aerial_vel[i] = v;
  }
  for (int j = 0; j < ng; ++j) {
    double rate = std::clamp(winch_rate.at(j), -r.max_rate_winch, r.max_rate_winch);
    if (failed && options_.failed_actuator == na + j) rate = 0.0;
    im.winch_rate[j] = rate;
  }
  const int nobs = static_cast<int>(scenario_.obstacles.size());
  const int n = std::max(1, static_cast<int>(dt / options_.timestep + 0.5));
  const double h = options_.timestep;
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < na; ++i) {
      im.aerial[i] += h * im.aerial_vel[i];
      // UAVs stay inside the workspace and above their minimum height
      im.aerial[i] = im.aerial[i].cwiseMax(r.workspace.lo).cwiseMin(r.workspace.hi);
      for (int c = 0; c < 3; ++c) im.d->mocap_pos[3 * (nobs + i) + c] = im.aerial[i][c];
    }
    for (int j = 0; j < ng; ++j) {
      im.winch[j] = std::max(0.0, im.winch[j] + h * im.winch_rate[j]);
      im.m->tendon_range[2 * (na + j) + 1] = im.winch[j];
    }
    place_obstacles(im.d->time + h);
    mj_step(im.m, im.d);
  }
  raise_pending("mj_step");
  read_state();
}

void Simulator::read_state() {
  const Impl& im = *impl_;
  const RobotParams& r = scenario_.robot;
  state_.time = im.d->time;
  state_.platform = Vec3(im.d->qpos[0], im.d->qpos[1], im.d->qpos[2]);
  state_.platform_velocity = Vec3(im.d->qvel[0], im.d->qvel[1], im.d->qvel[2]);
  state_.aerial = im.aerial;
  state_.aerial_velocity = im.aerial_vel;
  state_.winch_lengths = im.winch;
  state_.winch_rates = im.winch_rate;
  state_.tensions.assign(im.d->sensordata, im.d->sensordata + r.n_cables());
}

const mjModel* Simulator::model() const {
  return impl_->m;
}
mjData* Simulator::data() const {
  return impl_->d;
}

void Simulator::place_platform(const Vec3& p) {
  for (int c = 0; c < 3; ++c) impl_->d->qpos[c] = p[c];
  for (int c = 0; c < 6; ++c) impl_->d->qvel[c] = 0.0;
}

void Simulator::place_obstacles(double time) {
  for (size_t o = 0; o < scenario_.obstacles.size(); ++o)
    for (int c = 0; c < 3; ++c)
      impl_->d->mocap_pos[3 * o + c] =
          scenario_.obstacles[o].bottom_center()[c] + scenario_.obstacle_velocity[c] * time;
}

std::vector<Obstacle> Simulator::obstacles() const {
  return obstacles_at(scenario_.obstacles, scenario_.obstacle_velocity, state_.time);
}

Clearance Simulator::clearance(const BodyRadii& radii) const {
  return ctap::clearance(scenario_.robot, obstacles(), state_.configuration(), radii);
}

}  // namespace ctap
