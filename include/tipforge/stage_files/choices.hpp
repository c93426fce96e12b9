#pragma once
/// \file
/// The spellings of the fit's and the clustering's choices in job files and stage files, for
/// from_string (tipforge/core/enum_names.hpp). They belong next to their enums (fit/surface_fit.hpp,
/// cluster/clustering.hpp) once those modules adopt enum_names; until then the stage files and the
/// pipeline read them from here.

#include "tipforge/cluster/clustering.hpp"
#include "tipforge/core/enum_names.hpp"
#include "tipforge/fit/surface_fit.hpp"

#include <array>

namespace tipforge {

/// "height_field", "paper" (as to_string(SurfaceParameterisation)).
constexpr std::array<EnumName<SurfaceParameterisation>, 2> enum_names(SurfaceParameterisation) {
  return {{{SurfaceParameterisation::height_field, "height_field"}, {SurfaceParameterisation::paper, "paper"}}};
}

/// "automatic", "branch_and_bound", "branch_and_price", "uniform_cost" (as to_string(ClusteringSearch)).
constexpr std::array<EnumName<ClusteringSearch>, 4> enum_names(ClusteringSearch) {
  return {{{ClusteringSearch::automatic, "automatic"},
           {ClusteringSearch::branch_and_bound, "branch_and_bound"},
           {ClusteringSearch::branch_and_price, "branch_and_price"},
           {ClusteringSearch::uniform_cost, "uniform_cost"}}};
}

}  // namespace tipforge
