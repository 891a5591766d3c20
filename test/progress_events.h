// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef LDC_TEST_PROGRESS_EVENTS_H
#define LDC_TEST_PROGRESS_EVENTS_H

// What parameters::progress promises, checked on the reports a test collected: each stage reports
// rising fractions below 1 and then 1 exactly once, as its last report, and stages do not
// interleave. Returns the stages in the order they reported.

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

inline std::vector<std::string> progress_stages(const std::vector<std::pair<std::string, double>>& events)
{
  std::vector<std::string> order;
  std::map<std::string, std::size_t> ends;
  double last = -1;
  for(const auto& e : events) {
    if(order.empty() || order.back() != e.first) {
      EXPECT_TRUE(order.empty() || ends[order.back()] == 1) << order.back() << " did not end before " << e.first;
      EXPECT_EQ(ends.count(e.first), 0u) << e.first << " reported again after another stage";
      order.push_back(e.first);
      ends[e.first] = 0;
      last = -1;
    }
    EXPECT_EQ(ends[e.first], 0u) << e.first << " reported after its end";
    EXPECT_GE(e.second, last) << e.first;
    EXPECT_GE(e.second, 0.0) << e.first;
    if(e.second >= 1) {
      EXPECT_EQ(e.second, 1.0) << e.first;
      ++ends[e.first];
    }
    last = e.second;
  }
  for(const auto& s : order) EXPECT_EQ(ends[s], 1u) << s << " did not end";
  return order;
}

#endif
