#include "relaxed_exploration.h"

#include <algorithm>
#include <functional>
#include <limits>

namespace adversary {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
using Entry = std::pair<double, int>;  // (cost, fact): ordered as Python's heapq orders tuples
}  // namespace

RelaxedExploration::RelaxedExploration(RelaxedTask task)
    : task_(std::move(task)),
      num_actions_(static_cast<int>(task_.cost.size())),
      is_goal_(task_.num_facts, 0),
      distinct_goals_(0),
      alive_(task_.num_operators, 1),
      cost_(task_.num_facts),
      supporter_(task_.num_facts),
      done_(task_.num_facts),
      remaining_(num_actions_),
      pre_count_(num_actions_),
      accumulated_(num_actions_),
      seen_(task_.num_facts, 0),
      chosen_(num_actions_, 0),
      op_counted_(task_.num_operators, 0) {
    std::vector<int> count(task_.num_facts + 1, 0);
    for (int a = 0; a < num_actions_; ++a) {
        pre_count_[a] = task_.pre_start[a + 1] - task_.pre_start[a];
        if (pre_count_[a] == 0) free_.push_back(a);
        for (int i = task_.pre_start[a]; i < task_.pre_start[a + 1]; ++i) ++count[task_.pre_facts[i] + 1];
    }
    for (int f = 0; f < task_.num_facts; ++f) count[f + 1] += count[f];
    pre_of_start_ = count;
    pre_of_.resize(task_.pre_facts.size());
    // actions in increasing index, as Python appends them
    for (int a = 0; a < num_actions_; ++a)
        for (int i = task_.pre_start[a]; i < task_.pre_start[a + 1]; ++i)
            pre_of_[count[task_.pre_facts[i]]++] = a;
    for (int fact : task_.goal) {
        if (!is_goal_[fact]) ++distinct_goals_;
        is_goal_[fact] = 1;
    }
}

void RelaxedExploration::set_alive(const unsigned char *alive) {
    for (int op = 0; op < task_.num_operators; ++op) alive_[op] = alive[op] != 0;
}

bool RelaxedExploration::explore(const int *state) {
    const RelaxedTask &t = task_;
    std::fill(cost_.begin(), cost_.end(), kInfinity);
    std::fill(supporter_.begin(), supporter_.end(), -1);
    std::fill(done_.begin(), done_.end(), 0);
    std::copy(pre_count_.begin(), pre_count_.end(), remaining_.begin());
    std::fill(accumulated_.begin(), accumulated_.end(), 0.0);
    heap_.clear();
    const int num_vars = static_cast<int>(t.offsets.size());
    for (int var = 0; var < num_vars; ++var) {
        int fact = t.offsets[var] + state[var];
        cost_[fact] = 0.0;
        heap_.emplace_back(0.0, fact);
    }
    for (int a : free_) {
        if (!alive_[t.op_of[a]]) continue;
        double c = t.cost[a];
        for (int i = t.eff_start[a]; i < t.eff_start[a + 1]; ++i) {
            int fact = t.eff_facts[i];
            if (c < cost_[fact]) {
                cost_[fact] = c;
                supporter_[fact] = a;
                heap_.emplace_back(c, fact);
            }
        }
    }
    std::greater<Entry> later;
    std::make_heap(heap_.begin(), heap_.end(), later);
    int goals_left = distinct_goals_;
    while (!heap_.empty() && goals_left > 0) {
        std::pop_heap(heap_.begin(), heap_.end(), later);
        const auto [value, fact] = heap_.back();
        heap_.pop_back();
        if (done_[fact]) continue;
        done_[fact] = 1;
        if (is_goal_[fact]) --goals_left;
        for (int j = pre_of_start_[fact]; j < pre_of_start_[fact + 1]; ++j) {
            int a = pre_of_[j];
            accumulated_[a] += value;
            if (--remaining_[a] != 0 || !alive_[t.op_of[a]]) continue;
            double reached = accumulated_[a] + t.cost[a];
            for (int i = t.eff_start[a]; i < t.eff_start[a + 1]; ++i) {
                int effect = t.eff_facts[i];
                if (reached < cost_[effect]) {
                    cost_[effect] = reached;
                    supporter_[effect] = a;
                    heap_.emplace_back(reached, effect);
                    std::push_heap(heap_.begin(), heap_.end(), later);
                }
            }
        }
    }
    return goals_left == 0;
}

double RelaxedExploration::h_add(const int *state) {
    if (!explore(state)) return kInfinity;
    double total = 0.0;
    for (int fact : task_.goal) total += cost_[fact];
    return total;
}

double RelaxedExploration::h_ff(const int *state) {
    if (!explore(state)) return kInfinity;
    const RelaxedTask &t = task_;
    stack_.clear();
    for (int fact : t.goal) {
        if (supporter_[fact] != -1 && !seen_[fact]) {
            seen_[fact] = 1;
            touched_facts_.push_back(fact);
            stack_.push_back(fact);
        }
    }
    double total = 0.0;
    while (!stack_.empty()) {
        int a = supporter_[stack_.back()];
        stack_.pop_back();
        if (chosen_[a]) continue;
        chosen_[a] = 1;
        touched_actions_.push_back(a);
        int op = t.op_of[a];
        if (!op_counted_[op]) {
            op_counted_[op] = 1;
            touched_ops_.push_back(op);
            total += t.cost[a];
        }
        for (int i = t.pre_start[a]; i < t.pre_start[a + 1]; ++i) {
            int fact = t.pre_facts[i];
            if (!seen_[fact] && supporter_[fact] != -1 && cost_[fact] > 0) {
                seen_[fact] = 1;
                touched_facts_.push_back(fact);
                stack_.push_back(fact);
            }
        }
    }
    for (int f : touched_facts_) seen_[f] = 0;
    for (int a : touched_actions_) chosen_[a] = 0;
    for (int op : touched_ops_) op_counted_[op] = 0;
    touched_facts_.clear();
    touched_actions_.clear();
    touched_ops_.clear();
    return total;
}

}  // namespace adversary
