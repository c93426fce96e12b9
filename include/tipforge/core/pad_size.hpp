#pragma once
/// \file
/// The footprint of a fingertip pad, shared by the contact areas, the fit, the solid and the
/// planner (docs/architecture.md, "Frames").

namespace tipforge {

/// Size of a fingertip pad in the fingertip frame F, mm: the footprint of the contact-area cuboid
/// ψ of eq. 1 (PadBox without its depth). Defaults are the job's `fingertip` defaults.
struct PadSize {
  double width_mm = 15.0;   ///< w: extent along X^F, the pad spans x ∈ [-w/2, w/2]
  double length_mm = 20.0;  ///< l: extent along Y^F (finger direction), y ∈ [-l/2, l/2]
};

}  // namespace tipforge
