// Explicit instantiation of the default planners, so that every translation
// unit that uses them shares one copy of the code and the build checks the
// whole template even where no test calls a member.
#include "planner/config.hpp"

namespace planner {

template class Planner<kDefaultLabels, kDefaultMaxWaypoints, kDefaultMaxPeaks, kDefaultMaxNoFly>;
template class Planner<12000, kDefaultMaxWaypoints, kDefaultMaxPeaks, kDefaultMaxNoFly>;

}  // namespace planner
