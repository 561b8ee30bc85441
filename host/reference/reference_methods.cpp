#include "reference/reference_methods.h"

#include <stdexcept>

namespace dfpbf::reference {

namespace {
const ReferenceMethod kMethods[] = {
    {"pbf", false, true, false},
    {"rpbf", false, true, false},
    {"dfpbf", false, false, true},
    {"rdfpbf", false, false, true},
    {"pbf_equality", true, true, false},
    {"dfsph", false, false, true, true},
};
}  // namespace

const ReferenceMethod& reference_method(const std::string& name) {
  for (const ReferenceMethod& m : kMethods)
    if (name == m.name) return m;
  throw std::invalid_argument("the reference solver has no counterpart of method \"" + name + "\"");
}

std::vector<std::string> reference_method_names() {
  std::vector<std::string> out;
  for (const ReferenceMethod& m : kMethods) out.emplace_back(m.name);
  return out;
}

}  // namespace dfpbf::reference
