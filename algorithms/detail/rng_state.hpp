#pragma once
// Rng <-> proto::RngState, shared by every snapshot in algorithms/.

#include <array>
#include <cstdint>
#include <string>

#include "algorithms/contracts.hpp"
#include "algorithms/rng.hpp"
#include "proto/algorithms.pb.h"

namespace evo::algorithms::detail {

/// The generator's four state words as a proto message.
inline proto::RngState rng_to_proto(const Rng& rng) {
  proto::RngState state;
  for (const std::uint64_t word : rng.state()) state.add_words(word);
  return state;
}

/// A generator from a snapshot. @throws InvalidInput naming `where` if the state is malformed.
inline Rng rng_from_proto(const proto::RngState& state, const std::string& where) {
  if (state.words_size() != 4) {
    throw InvalidInput(where + ": has " + std::to_string(state.words_size()) +
                       " words, an Rng state needs 4");
  }
  std::array<std::uint64_t, 4> words{};
  for (int i = 0; i < 4; ++i) words[static_cast<std::size_t>(i)] = state.words(i);
  if ((words[0] | words[1] | words[2] | words[3]) == 0) {
    throw InvalidInput(where + ": the all-zero Rng state is invalid");
  }
  return Rng::from_state(words);
}

}  // namespace evo::algorithms::detail
