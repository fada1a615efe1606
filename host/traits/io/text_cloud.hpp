// XYZ / CSV text clouds: one point per line, values split by commas, semicolons or whitespace.
// Columns come from a spec ("x,y,z,r,g,b", "_" skips a column, any other name is a scalar
// field), else from a header line of names, else from the count: 3 is x y z, 6 is x y z r g b,
// 9 is x y z r g b nx ny nz.
#pragma once
#include <string>
#include <string_view>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

// Errors name the file, the line and the column.
// `text` is the whole file; messages name it `name`.
Result<Cloud> ParseTextCloud(const std::string& name, std::string_view text, const std::string& column_spec = "");

}  // namespace phenorig::traits
