#include "ctap/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <mujoco/mujoco.h>

#include "ctap/model/statics.hpp"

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
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_mujoco_error;
    mju_user_warning = on_mujoco_warning;
  });
}
// MuJoCo 2.2 does not document its model compiler as thread-safe: simulators in different
// threads compile their models in turn (stepping is per mjData and needs no lock)
std::mutex g_compile;
void raise_pending(const char* where) {
  if (g_mujoco_error.empty()) return;
  const std::string msg = g_mujoco_error;
  g_mujoco_error.clear();
  throw std::runtime_error(std::string("MuJoCo error in ") + where + ": " + msg);
}

// [kg] a UAV body in the simulation: heavy, so that cable forces do not move it within a step
constexpr double kUavBodyMass = 1000.0;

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
  x << "    <body name=\"platform\" pos=\"" << v3(s.start) << "\">\n"
    << "      <joint name=\"platform\" type=\"free\" damping=\"" << options.platform_damping
    << "\"/>\n"
    << "      <geom type=\"sphere\" size=\"" << r.physical.platform << "\" mass=\""
    << r.platform_mass * options.payload_mass_scale
    << "\" rgba=\".9 .7 .1 1\" contype=\"0\" conaffinity=\"0\"/>\n"
    << "      <site name=\"platform\" size=\"0.01\"/>\n    </body>\n";
  // UAVs: heavy bodies on three slide joints whose positions and velocities are set every step
  // (driven kinematically). Unlike mocap bodies their velocity enters the cable's constraint, so
  // a UAV that pulls away from the platform is a moving anchor, not a jump in cable length.
  for (int i = 0; i < r.n_aerial(); ++i) {
    x << "    <body name=\"uav" << i << "\" pos=\"" << v3(s.start_aerial[i]) << "\">\n";
    for (const char* axis : {"x", "y", "z"})
      x << "      <joint name=\"uav" << i << axis << "\" type=\"slide\" axis=\""
        << (axis[0] == 'x'   ? "1 0 0"
            : axis[0] == 'y' ? "0 1 0"
                             : "0 0 1")
        << "\"/>\n";
    x << "      <geom type=\"cylinder\" size=\"" << r.physical.uav << " 0.02\" mass=\""
      << kUavBodyMass << "\" rgba=\".2 .4 .8 1\" contype=\"0\" conaffinity=\"0\"/>\n"
      << "      <site name=\"uav" << i << "\" size=\"0.01\"/>\n    </body>\n";
  }
  x << "  </worldbody>\n  <tendon>\n";
  auto tendon = [&](const std::string& name, const std::string& anchor, const char* limit) {
    x << "    <spatial name=\"" << name << "\" " << limit << " width=\"" << r.physical.cable
      << "\" rgba=\".1 .1 .1 1\">\n      <site site=\"" << anchor
      << "\"/>\n      <site site=\"platform\"/>\n    </spatial>\n";
  };
  for (int i = 0; i < r.n_aerial(); ++i) {
    std::ostringstream limit;
    limit.precision(17);
    const double scale =
        options.aerial_length_scale.empty() ? 1.0 : options.aerial_length_scale.at(i);
    limit << "limited=\"true\" range=\"0 " << r.aerial_cable_lengths[i] * scale
          << "\" solreflimit=\"" << options.cable_timeconst
          << " 1\" solimplimit=\"0.95 0.99 0.001\"";
    tendon("aerial" + std::to_string(i), "uav" + std::to_string(i), limit.str().c_str());
  }
  for (int j = 0; j < r.n_ground(); ++j)
    tendon("ground" + std::to_string(j), "winch" + std::to_string(j), "limited=\"false\"");
  x << "  </tendon>\n  <actuator>\n";
  // a winch pulls: a negative force along its tendon; the control is the tension [N]
  for (int j = 0; j < r.n_ground(); ++j)
    x << "    <motor name=\"winch" << j << "\" tendon=\"ground" << j
      << "\" gear=\"-1\" ctrllimited=\"false\"/>\n";
  x << "  </actuator>\n  <sensor>\n";
  for (int i = 0; i < r.n_aerial(); ++i)
    x << "    <tendonlimitfrc tendon=\"aerial" << i << "\"/>\n";
  x << "  </sensor>\n</mujoco>\n";
  return x.str();
}

struct Simulator::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<double> winch;           // commanded winch lengths
  std::vector<double> ff;              // feed-forward tensions now
  std::vector<double> ff_from, ff_to;  // ramped over the current control period
  std::vector<double> tension;         // each cable's tension at the last time step
  // sums over the current control period
  std::vector<double> sum, peak;
  std::vector<int> slack;
  int steps = 0;
  std::vector<int> uav_qpos, uav_dof;  // first of each UAV's three slide joints
  std::vector<Vec3> aerial;            // commanded UAV positions
  std::vector<Vec3> aerial_vel;        // commanded UAV velocities
  std::vector<Vec3> uav_vel;           // the UAVs' velocities (lagging the command)
  std::vector<double> winch_rate;      // commanded winch rates

  // place UAV i at `p` moving at `v` (kinematic drive), its weight held
  void drive_uav(int i, const Vec3& p, const Vec3& v, const Vec3& start) {
    for (int c = 0; c < 3; ++c) {
      d->qpos[uav_qpos[i] + c] = p[c] - start[c];
      d->qvel[uav_dof[i] + c] = v[c];
    }
    d->qfrc_applied[uav_dof[i] + 2] = kUavBodyMass * -m->opt.gravity[2];
  }
  ~Impl() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

Simulator::Simulator(const Scenario& scenario, const SimOptions& options)
    : scenario_(scenario), options_(options), impl_(std::make_unique<Impl>()) {
  if (!(options.payload_mass_scale > 0.0) ||
      (!options.aerial_length_scale.empty() &&
       static_cast<int>(options.aerial_length_scale.size()) != scenario.robot.n_aerial()))
    throw std::invalid_argument("Simulator: a payload mass scale > 0 and one length scale per UAV");
  for (double k : options.aerial_length_scale)
    if (!(k > 0.0)) throw std::invalid_argument("Simulator: cable length scales must be > 0");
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
  {
    const std::lock_guard<std::mutex> lock(g_compile);
    impl_->m = mj_loadXML("ctap.xml", vfs.get(), error, sizeof(error));
  }
  mj_deleteVFS(vfs.get());
  raise_pending("mj_loadXML");
  if (!impl_->m) throw std::runtime_error(std::string("MuJoCo could not load the model: ") + error);
  impl_->d = mj_makeData(impl_->m);
  for (int i = 0; i < scenario.robot.n_aerial(); ++i) {
    const std::string name = "uav" + std::to_string(i) + "x";
    const int jnt = mj_name2id(impl_->m, mjOBJ_JOINT, name.c_str());
    impl_->uav_qpos.push_back(impl_->m->jnt_qposadr[jnt]);
    impl_->uav_dof.push_back(impl_->m->jnt_dofadr[jnt]);
  }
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
  im.uav_vel.assign(scenario_.robot.n_aerial(), Vec3::Zero());
  const RobotParams& r = scenario_.robot;
  im.winch = winch_lengths(r, scenario_.start);
  im.winch_rate.assign(r.n_ground(), 0.0);
  im.tension.assign(r.n_cables(), 0.0);
  im.ff = start_winch_feedforward(r, scenario_.start, scenario_.start_aerial);
  for (int i = 0; i < 3; ++i) im.d->qpos[i] = scenario_.start[i];
  set_actuators(im.aerial, im.winch);
  state_.time = 0.0;
  settle(1.0);
  im.d->time = 0.0;
  read_state();
}

void Simulator::set_actuators(const std::vector<Vec3>& aerial,
                              const std::vector<double>& winch_commands,
                              const std::vector<double>& winch_feedforward) {
  Impl& im = *impl_;
  im.aerial = aerial;
  im.winch = winch_commands;
  if (!winch_feedforward.empty()) im.ff = winch_feedforward;
  im.uav_vel.assign(scenario_.robot.n_aerial(), Vec3::Zero());
  for (int i = 0; i < scenario_.robot.n_aerial(); ++i)
    im.drive_uav(i, aerial[i], Vec3::Zero(), scenario_.start_aerial[i]);
}

const std::vector<double>& Simulator::winch_feedforward() const {
  return impl_->ff;
}

void Simulator::begin_period() {
  Impl& im = *impl_;
  const int m = scenario_.robot.n_cables();
  im.sum.assign(m, 0.0);
  im.peak.assign(m, 0.0);
  im.slack.assign(m, 0);
  im.steps = 0;
  im.ff_from = im.ff_to = im.ff;
}

void Simulator::substep() {
  Impl& im = *impl_;
  const RobotParams& r = scenario_.robot;
  const int na = r.n_aerial(), ng = r.n_ground();
  mj_step1(im.m, im.d);  // positions and velocities: the tendons' lengths and rates now
  for (int j = 0; j < ng; ++j) {
    const double len = im.d->ten_length[na + j], rate = im.d->ten_velocity[na + j];
    const double t = winch_tension(r, len, rate - im.winch_rate[j], im.winch[j], im.ff[j]);
    im.d->ctrl[j] = t;
    im.tension[na + j] = t;
    im.winch[j] = winch_give_way(r, len, im.winch[j], im.ff[j]);
  }
  mj_step2(im.m, im.d);
  for (int i = 0; i < na; ++i) im.tension[i] = std::abs(im.d->sensordata[i]);
  for (int k = 0; k < r.n_cables(); ++k) {
    im.sum[k] += im.tension[k];
    im.peak[k] = std::max(im.peak[k], im.tension[k]);
    im.slack[k] += im.tension[k] < 0.5 * r.tension_min;
  }
  ++im.steps;
}

void Simulator::settle(double seconds) {
  Impl& im = *impl_;
  im.winch_rate.assign(scenario_.robot.n_ground(), 0.0);  // held still
  im.uav_vel.assign(scenario_.robot.n_aerial(), Vec3::Zero());
  const int n = static_cast<int>(seconds / options_.timestep + 0.5);
  begin_period();
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < scenario_.robot.n_aerial(); ++i)
      im.drive_uav(i, im.aerial[i], Vec3::Zero(), scenario_.start_aerial[i]);
    substep();
  }
  raise_pending("mj_step");
  read_state();
}

void Simulator::step(const std::vector<Vec3>& uav_velocity, const std::vector<double>& winch_rate,
                     double dt, const std::vector<double>& winch_feedforward) {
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
  const int n = std::max(1, static_cast<int>(dt / options_.timestep + 0.5));
  const double h = options_.timestep;
  begin_period();
  if (!winch_feedforward.empty()) im.ff_to = winch_feedforward;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < ng; ++j)
      im.ff[j] = im.ff_from[j] + (im.ff_to[j] - im.ff_from[j]) * (k + 1) / n;
    const double lag = std::min(1.0, h / std::max(h, options_.uav_velocity_timeconst));
    for (int i = 0; i < na; ++i) {
      im.uav_vel[i] += lag * (im.aerial_vel[i] - im.uav_vel[i]);
      // UAVs stay inside the workspace and above their minimum height
      const Vec3 next = (im.aerial[i] + h * im.uav_vel[i])
                            .cwiseMax(r.uav_workspace.lo)
                            .cwiseMin(r.uav_workspace.hi);
      im.uav_vel[i] = (next - im.aerial[i]) / h;
      im.drive_uav(i, im.aerial[i], im.uav_vel[i], scenario_.start_aerial[i]);
      im.aerial[i] = next;
    }
    for (int j = 0; j < ng; ++j) im.winch[j] = std::max(0.0, im.winch[j] + h * im.winch_rate[j]);
    place_obstacles(im.d->time + h);
    substep();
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
  state_.aerial_velocity = im.uav_vel;
  const int m = r.n_cables();
  state_.winch_lengths.resize(r.n_ground());
  for (int j = 0; j < r.n_ground(); ++j)  // the straight tendon, at the integrated position
    state_.winch_lengths[j] = (state_.platform - r.ground_anchors[j]).norm();
  state_.winch_commands = im.winch;
  state_.winch_rates = im.winch_rate;
  state_.tensions = im.tension;
  CablePeriod& c = state_.period;
  c.end_time = state_.time;
  c.duration = im.steps * options_.timestep;
  c.mean.assign(m, 0.0);
  c.peak.assign(m, 0.0);
  c.slack_fraction.assign(m, 0.0);
  for (int k = 0; k < m && im.steps > 0; ++k) {
    c.mean[k] = im.sum[k] / im.steps;
    c.peak[k] = im.peak[k];
    c.slack_fraction[k] = static_cast<double>(im.slack[k]) / im.steps;
  }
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
  for (size_t o = 0; o < scenario_.obstacles.size(); ++o) {
    const Obstacle& ob = scenario_.obstacles[o];
    const Vec3 at =
        ob.bottom_center() + ob.motion().offset(time) + scenario_.obstacle_velocity * time;
    for (int c = 0; c < 3; ++c) impl_->d->mocap_pos[3 * o + c] = at[c];
  }
}

std::vector<Obstacle> Simulator::obstacles() const {
  return obstacles_at(scenario_.obstacles, scenario_.obstacle_velocity, state_.time);
}

Clearance Simulator::clearance(const BodyRadii& radii) const {
  return ctap::clearance(scenario_.robot, obstacles(), state_.configuration(), radii);
}

}  // namespace ctap
