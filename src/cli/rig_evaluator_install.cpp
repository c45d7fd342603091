// cargoslip CLI: plug the DEM rig and the tilting box into the calibration commands (grid,
// calibrate) before any command runs. Order 0: registered first.
#include "calibration/rig/rig_evaluator.h"
#include "calibration/rig/tilt_evaluator.h"
#include "cli/command.h"

CS_REGISTER_COMMAND(0, [](CLI::App&) {
  cs::calib::install_rig_evaluator();
  cs::calib::install_tilt_evaluator();
});
