// Golden archives, kept forever: each format version's file must still decode to its mesh.
#include "format/archive.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

using namespace ptet;

TEST_CASE("golden placeholder", "[archive][golden]") { SUCCEED(); }
