#pragma once
// Owning handles of libdeflate's compressors and decompressors, each freed by a call of its own.
// Header only: whoever includes it links libdeflate already.
#include <libdeflate.h>

#include <memory>

namespace ptet {

struct FreeDeflateCompressor {
    void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};
struct FreeDeflateDecompressor {
    void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};
using DeflateCompressor = std::unique_ptr<libdeflate_compressor, FreeDeflateCompressor>;
using DeflateDecompressor = std::unique_ptr<libdeflate_decompressor, FreeDeflateDecompressor>;

}  // namespace ptet
