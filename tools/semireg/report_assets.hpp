#pragma once
// The HTML report's template and the three.js files it inlines, embedded at build time
// (cmake/embed_report_assets.cmake writes report_assets.cpp into the build folder).
#include <string>

namespace semireg::tool {

std::string report_template();    //!< tools/semireg/report_template.html
std::string three_core_js();      //!< three/build/three.core.js ("" without three.js)
std::string three_module_js();    //!< three/build/three.module.js
std::string orbit_controls_js();  //!< three/examples/jsm/controls/OrbitControls.js
std::string three_js_version();   //!< "0.187.0", or "" when the build found no three.js

}  // namespace semireg::tool
