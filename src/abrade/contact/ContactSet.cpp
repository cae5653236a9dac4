#include "abrade/contact/ContactSet.hpp"

namespace abrade {

void ContactSet::rebuild(std::vector<std::uint64_t>&& sortedKeys, const DroppedPair& dropped) {
    // Outputs are carried with the history, so that statistics and the time-step estimate
    // read between a rebuild and the next force pass still see every touching contact.
    HistoryColumns carried;
    OutputColumns carriedOutput;
    carried.assignEmpty(sortedKeys.size());
    carriedOutput.assignEmpty(sortedKeys.size());
    std::size_t old = 0;
    for (std::size_t i = 0; i < sortedKeys.size(); ++i) {
        while (old < keys.size() && keys[old] < sortedKeys[i]) {
            if (dropped) dropped(keys[old], history[old]);
            ++old;
        }
        if (old < keys.size() && keys[old] == sortedKeys[i]) {
            carried.set(i, history[old]);
            carriedOutput.set(i, output[old]);
            ++old;
        }
    }
    if (dropped)
        for (; old < keys.size(); ++old)
            dropped(keys[old], history[old]);
    keys = std::move(sortedKeys);
    first.resize(keys.size());
    second.resize(keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
        first[i] = keyFirst(keys[i]);
        second[i] = keySecond(keys[i]);
    }
    history = std::move(carried);
    output = std::move(carriedOutput);
}

} // namespace abrade
