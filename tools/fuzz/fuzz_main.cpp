// The libFuzzer entry point of one target, chosen at build time (PTET_FUZZ_TARGET).
#include "tools/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const ptet::fuzz::Target& target = ptet::fuzz::target(PTET_FUZZ_TARGET);
    target.run(data, size);
    return 0;
}
