/// History carried across contact-list rebuilds by sorted keys.

#include "abrade/contact/ContactSet.hpp"

#include <gtest/gtest.h>

namespace abrade {
namespace contact_set_test {

TEST(ContactSet, RebuildCarriesTheHistoryOfKeptPairsAndStartsNewOnesEmpty) {
    ContactSet set;
    set.rebuild({pairKey(0, 1), pairKey(0, 5), pairKey(2, 3)});
    set.history.set(0, ShearHistory{Vec3(1, 2, 3), 4, 0});
    set.history.set(2, ShearHistory{Vec3::Zero(), 0, 7});
    set.output.set(2, ContactOutput{0, 0, 1e-5});
    set.rebuild({pairKey(0, 1), pairKey(1, 2), pairKey(2, 3), pairKey(4, 9)});
    ASSERT_EQ(set.size(), 4u);
    EXPECT_EQ(set.history[0].shearForce, Vec3(1, 2, 3));
    EXPECT_EQ(set.history[0].slidingDistance, 4);
    EXPECT_EQ(set.history[1].shearForce, Vec3::Zero());
    EXPECT_EQ(set.history[2].frictionalWork, 7);
    EXPECT_EQ(set.output[2].overlap, 1e-5); // a touching pair still counts after a rebuild
    EXPECT_EQ(set.output[1].overlap, 0);
    EXPECT_EQ(set.history[3].slidingDistance, 0);
    EXPECT_EQ(set.first[3], 4);
    EXPECT_EQ(set.second[3], 9);
}

TEST(ContactSet, KeysOrderByFirstThenSecond) {
    EXPECT_LT(pairKey(1, 1000000), pairKey(2, 0));
    EXPECT_EQ(keyFirst(pairKey(123456, 654321)), 123456);
    EXPECT_EQ(keySecond(pairKey(123456, 654321)), 654321);
}

} // namespace contact_set_test
} // namespace abrade
