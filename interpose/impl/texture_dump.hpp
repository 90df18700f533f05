// HDRSHIM_TEXTURE_DUMP: each texture the program uploads, written once as <hash>.png by a
// thread of its own, so that the program's upload only pays for the hash and one copy.
#pragma once

#include <cstdint>
#include <string>

#include "texture_upload.hpp"

namespace hdrshim {

// Queues the upload for writing unless its hash was queued before or the queue holds its
// budget (256 MiB) already, in which case it is left out and a later upload of it tries again.
// Never throws; errors are logged once.
void dump_texture(const std::string& dir, std::uint64_t hash, const TextureUpload& upload);

}  // namespace hdrshim
