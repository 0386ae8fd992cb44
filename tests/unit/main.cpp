// The one unit-test executable; its folders mirror engine/ and geometry/.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
