#include "abrade/contact/ContactSet.hpp"

namespace abrade {

void ContactSet::rebuild(std::vector<std::uint64_t>&& sortedKeys) {
    std::vector<ShearHistory> carried(sortedKeys.size());
    std::size_t old = 0;
    for (std::size_t i = 0; i < sortedKeys.size(); ++i) {
        while (old < keys.size() && keys[old] < sortedKeys[i]) ++old;
        if (old < keys.size() && keys[old] == sortedKeys[i]) carried[i] = history[old];
    }
    keys = std::move(sortedKeys);
    first.resize(keys.size());
    second.resize(keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
        first[i] = keyFirst(keys[i]);
        second[i] = keySecond(keys[i]);
    }
    history = std::move(carried);
    output.assign(keys.size(), ContactOutput{});
}

} // namespace abrade
