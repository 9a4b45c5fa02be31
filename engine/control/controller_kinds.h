#pragma once
// Every controller kind in one table (controller_kinds.cc): its [controller] kind name and the
// function that designs it at one load on the reduced design model. Nothing outside
// engine/control/ asks which kind a controller is: the loops take its laws
// (linear_controller.h), the reports its SchedulePoint; `has_controller` says whether there is
// one at all (kind "none" is the passive structure: no schedule is built).
//
// How to add a kind: a value in ControllerKind and its name in ControllerParameters::visit's
// choice list (controller_parameters.h), its parameters as a sub-table of ControllerParameters,
// a design function that fills the SchedulePoint's laws (both domains, one state order for
// every load), and one line in the table of controller_kinds.cc; tests in tests/control/.

#include <string_view>

#include "engine/control/controller_parameters.h"
#include "engine/control/modal_model.h"
#include "engine/control/schedule_point.h"

namespace buckle::control {

struct ControllerKindEntry {
  ControllerKind kind;
  std::string_view name;
  // Fills `point` (load_N and reduced set) for `parameters`; throws DesignFailure. Null for
  // the kind that has no controller.
  void (*design)(SchedulePoint& point, const DesignPlant& plant, const ControllerParameters& parameters);
};

const ControllerKindEntry& controller_kind(ControllerKind kind);
std::string_view kind_name(ControllerKind kind);

// Whether the parameters describe a controller (any kind but "none").
bool has_controller(const ControllerParameters& parameters);

// The basis load F_b used for a design at load F (controller.modal_basis).
double basis_load_for(const ModalBasisParameters& basis, double design_load_N, double F_cr_N);

// One design point: basis, reduction, the kind's design. Throws DesignFailure.
SchedulePoint design_point(const DesignPlant& plant, const ControllerParameters& parameters, double load_N);
// The same on a given reduced model (which must be the one at basis_load_for(load_N)): the
// kind's design only. Throws DesignFailure.
SchedulePoint design_point_on(const DesignPlant& plant, ReducedModel reduced, const ControllerParameters& parameters,
                              double load_N);

}  // namespace buckle::control
