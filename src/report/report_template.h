// The report page with the viewer inlined (generated from web/ by
// cmake/embed_report_template.cmake); the scene and report go where the page says <!--C2C-DATA-->.
#pragma once

#include <string_view>

namespace c2c::report::detail {

std::string_view report_template();

}  // namespace c2c::report::detail
