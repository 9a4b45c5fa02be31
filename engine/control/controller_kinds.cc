#include "engine/control/controller_kinds.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "engine/control/design_failure.h"
#include "engine/control/integral_lqg.h"
#include "engine/control/lqr_controller.h"

namespace buckle::control {
namespace {

// The registry: one line per kind.
constexpr std::array kKinds = {
    ControllerKindEntry{ControllerKind::none, "none", nullptr},
    ControllerKindEntry{ControllerKind::lqr, "lqr", &design_lqr_point},
    ControllerKindEntry{ControllerKind::integral_lqr, "integral_lqr", &design_lqr_point},
    ControllerKindEntry{ControllerKind::integral_lqg, "integral_lqg", &design_lqg_point},
};

}  // namespace

const ControllerKindEntry& controller_kind(ControllerKind kind) {
  const auto it = std::find_if(kKinds.begin(), kKinds.end(), [&](const auto& e) { return e.kind == kind; });
  if (it == kKinds.end()) throw std::logic_error("controller kind without a registry entry");
  return *it;
}

std::string_view kind_name(ControllerKind kind) { return controller_kind(kind).name; }

bool has_controller(const ControllerParameters& p) { return controller_kind(p.kind).design != nullptr; }

double basis_load_for(const ModalBasisParameters& basis, double F, double F_cr) {
  switch (basis.mode) {
    case BasisMode::unloaded: return 0.0;
    case BasisMode::fixed: return basis.load_N;
    case BasisMode::schedule: return std::min(F, basis.cap_fraction * F_cr);
  }
  return 0.0;
}

SchedulePoint design_point(const DesignPlant& plant, const ControllerParameters& p, double F) {
  const double F_b = basis_load_for(p.modal_basis, F, plant.F_cr_N);
  return design_point_on(plant, reduce(plant, compute_modal_basis(plant, F_b)), p, F);
}

SchedulePoint design_point_on(const DesignPlant& plant, ReducedModel reduced, const ControllerParameters& p,
                              double F) {
  const ControllerKindEntry& kind = controller_kind(p.kind);
  if (!kind.design) throw std::logic_error(std::string("no controller to design for kind ") + std::string(kind.name));
  SchedulePoint s;
  s.load_N = F;
  s.reduced = std::move(reduced);
  kind.design(s, plant, p);
  return s;
}

}  // namespace buckle::control
