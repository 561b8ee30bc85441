#include "app/bodies_observer.h"

#include "engine/rigid_bodies.h"
#include "engine/simulation.h"

#include <glm/glm.hpp>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace dfpbf::app {

const char* BodiesObserver::header() {
  return "step,time,body,name,x,y,z,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,vx,vy,vz,wx,wy,wz,fx,fy,fz,tx,ty,tz";
}

BodiesObserver::BodiesObserver(const std::string& final_path)
    : final_path_(final_path), partial_path_(final_path + ".partial") {
  file_ = std::fopen(partial_path_.c_str(), "w");
  if (!file_) throw std::runtime_error(partial_path_ + ": cannot create: " + std::strerror(errno));
  std::fprintf(file_, "%s\n", header());
}

BodiesObserver::~BodiesObserver() {
  if (file_) std::fclose(file_);
}

void BodiesObserver::on_step(Simulation& sim, const StepReport& r) {
  const RigidBodies* bodies = sim.bodies();
  if (!bodies || !file_) return;
  const std::vector<BodyForce>& forces = sim.body_forces();
  for (std::size_t k = 0; k < bodies->count(); ++k) {
    if (!bodies->sample(k).dynamic) continue;
    const RigidBodyState& s = bodies->state(k);
    glm::dvec3 f(0.0), tau(0.0);
    if (k + 1 < forces.size()) {
      f = glm::dvec3(forces[k + 1].force[0], forces[k + 1].force[1], forces[k + 1].force[2]);
      tau = glm::dvec3(forces[k + 1].torque[0], forces[k + 1].torque[1], forces[k + 1].torque[2]);
    }
    const glm::dvec3 tc = tau - glm::cross(s.centre, f);  // about the centre of mass
    const glm::dvec3 rpy = roll_pitch_yaw_degrees(s.orientation);
    const glm::dquat& q = s.orientation;
    std::fprintf(file_,
                 "%ld,%.9g,%zu,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                 "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                 r.step, r.time, k + 1, bodies->sample(k).name.c_str(), s.centre.x, s.centre.y, s.centre.z, q.w, q.x,
                 q.y, q.z, rpy.x, rpy.y, rpy.z, s.velocity.x, s.velocity.y, s.velocity.z, s.angular_velocity.x,
                 s.angular_velocity.y, s.angular_velocity.z, f.x, f.y, f.z, tc.x, tc.y, tc.z);
  }
  if (r.step % 50 == 0) std::fflush(file_);
  if (std::ferror(file_)) throw std::runtime_error(partial_path_ + ": write failed");
}

void BodiesObserver::on_finish(Simulation&) {
  if (!file_) return;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throw std::runtime_error(partial_path_ + ": close failed");
  if (std::rename(partial_path_.c_str(), final_path_.c_str()) != 0)
    throw std::runtime_error(final_path_ + ": cannot rename from " + partial_path_ + ": " + std::strerror(errno));
}

void BodiesObserver::on_failure(const RunOutcome&) noexcept {
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

}  // namespace dfpbf::app
