#include "sim/free_camera.h"

#include "sim/se3.h"

namespace unveil {

void FreeCamera::Advance(double dt) { IntegrateBodyTwist(V_C_, dt, &X_WC_); }

}  // namespace unveil
