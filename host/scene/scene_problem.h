// A problem of a whole scene found after every value was read (a size or a time bound that no
// single key breaks alone): the key most likely responsible, and the text that follows
// "FILE: key 'KEY': " in the loader's message, so that the loader adds the file and any --set
// note the same way as for a bad value.
#pragma once

#include <string>

namespace dfpbf {

struct SceneProblem {
  std::string key;   // "particle_radius", "time.dt"
  std::string text;  // "r = 1e-09 m would need about 2.7e+26 fluid particles ..."
};

}  // namespace dfpbf
