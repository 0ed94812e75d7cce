#pragma once
// The drawbar coupling the cooperative tractor's model predicts with
// (components/model/coupled_tractor_model.hpp), taken from the dynamic plant's vehicle: its
// lengths, the trailer's mass and centre of gravity, each tractor axle's cornering stiffness at
// its static load and the trailer's rolling resistance at its axle load. The operator of a real
// tractor enters the trailer and its load; in the HIL the scenario's plant section is that entry,
// so a loaded trailer is predicted with its own mass (hil/plant/sdd.md, "Dynamic plant").
#include "components/model/drawbar_coupling.hpp"
#include "hil/plant/rich_plant_config.hpp"

namespace hitch::app {

model::DrawbarCoupling drawbar_coupling_of(const hil::RichPlantConfig& config) noexcept;

}  // namespace hitch::app
