// The keys of one rigid body, "bodies[i]" (scene.h, RigidBodySettings; docs/scenes.md). The
// checks that need the mesh itself (it exists, is closed and lies inside the container) are the
// section reader's (scene_sections.cpp, read_bodies).
#include "scene/scene_key_builder.h"

namespace dfpbf::keys {

Section<RigidBodySettings> body_section() {
  Section<RigidBodySettings> s{
      section_info("bodies[i]", "object", Need::required,
                   "an object {\"mesh\": \"file.obj\", \"position\": [x, y, z], ...}", "",
                   "one rigid body: a closed triangle mesh, static or dynamic"),
      {}};
  Declare<RigidBodySettings> d(s);
  d.text("name", &RigidBodySettings::name,
         "names the body in `bodies.csv` and the run's log; empty: `body<i>` with i its 1-based place in the array");
  required(d.text("mesh", &RigidBodySettings::mesh,
                  "a Wavefront OBJ file, closed and consistently oriented (counter-clockwise seen from outside); a "
                  "relative name is taken from the scene file's folder (the shipped meshes: `meshes/box.obj`, "
                  "`meshes/lifebuoy.obj`, `meshes/lighthouse.obj`, `meshes/boat_hull.obj`, made by "
                  "tools/make-meshes.py)"));
  d.vec3("position", &RigidBodySettings::position,
         "translation of the mesh's coordinates, m, applied last; the placed mesh lies inside the container");
  d.vec3("rotation", &RigidBodySettings::rotation,
         "rotation of the mesh, degrees about x, then y, then z, applied after the scale and before the translation");
  d.number("scale", &RigidBodySettings::scale, positive(), "uniform scale of the mesh's coordinates");
  d.boolean("dynamic", &RigidBodySettings::dynamic,
            "false: a static body (zero velocity, never moves); true: moved by the fluid's force and torque, its "
            "weight and its contacts ([physics.md, rigid bodies](physics.md#rigid-bodies))");
  d.number("density", &RigidBodySettings::density, positive(),
           "kg/m³ of the solid: its mass is density times the mesh's volume (dynamic bodies)");
  d.vec3("velocity", &RigidBodySettings::velocity, "initial velocity of the centre of mass, m/s (dynamic bodies)");
  d.vec3("angular_velocity", &RigidBodySettings::angular_velocity,
         "initial angular velocity, rad/s (dynamic bodies)");
  d.number("friction", &RigidBodySettings::friction, non_negative(),
           "Coulomb friction coefficient of its contacts with the container and the static bodies");
  d.integer("seed", &RigidBodySettings::seed, 0, 2147483647, "an integer in [0, 2147483647]",
            "seed of the Poisson-disk surface sampling: the same seed gives the same points on every machine");
  d.number("spacing", &RigidBodySettings::spacing, positive(),
           "distance between neighbouring boundary particles of this body, in particle radii: no two of its "
           "Poisson-disk samples are closer. 1.0 (r) keeps the fluid out where a wave hits hard; the container's "
           "lattice has its own, `boundary.spacing`");
  finish(s, RigidBodySettings{});
  return s;
}

}  // namespace dfpbf::keys
