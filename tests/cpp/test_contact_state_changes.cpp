// The record of contact points changing state within Newton (contact/contact_state_changes.hpp):
// counts, the last change, the order and the message; a failing tipping-floor run names them.
#include <gtest/gtest.h>

#include <string>

#include "elastoslide/contact/contact_state_changes.hpp"

using namespace elastoslide;

TEST(ContactStateChanges, CountsEachPointsChangesAndNamesTheMostFrequentFirst) {
  ContactStateChanges changes;
  changes.start(3);
  // Point 0 stays stuck; point 1 flips stick/slip 5 times; point 2 opens and closes 4 times.
  const ContactState one[] = {ContactState::stick, ContactState::slip, ContactState::stick, ContactState::slip,
                              ContactState::stick, ContactState::slip};
  const ContactState two[] = {ContactState::open, ContactState::stick, ContactState::open, ContactState::stick,
                              ContactState::open, ContactState::open};
  for (int k = 0; k < 6; ++k) {
    changes.record(0, ContactState::stick);
    changes.record(1, one[k]);
    changes.record(2, two[k]);
  }
  changes.record(7, ContactState::slip);  // outside the step's points: ignored
  const std::vector<Index> nodes{10, 11, 12};
  EXPECT_EQ(changes.summary(nodes), "2 contact points changed state 4 or more times within Newton: point 1 (node 11) "
                                    "5 times, last stick -> slip; point 2 (node 12) 4 times, last stick -> open");
  EXPECT_EQ(changes.summary(nodes, 6), "");
  changes.start(3);  // a new step forgets the last one
  EXPECT_EQ(changes.summary(nodes, 1), "");
}
