#pragma once
// The result file's format (HDF5, schema version kSchemaVersion of
// core/version.hpp): every
// dataset a run may write, the games' (GamePlugin::outputs) included.
// write_run_file refuses a dataset it does not declare, and
// docs/output-format.md is its output (`wolf schema`; a test keeps the two
// equal).
#include <string>
#include <vector>

#include "wolf/io/output_schema.hpp"

namespace wolf {

std::vector<OutputSection> output_schema();

// docs/output-format.md: the root attributes, the sections' tables, the
// group attributes.
std::string output_format_document();

}  // namespace wolf
