#pragma once
// SHA-256 (FIPS 180-4) of a byte string, as lowercase hex: the config hash in provenance.
#include <string>

namespace granbeam {

std::string sha256_hex(const std::string& data);

}  // namespace granbeam
