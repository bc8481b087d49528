#pragma once
/// @file
/// The one ENMPC search: exact branch and bound of objective (13) over the switch sequences of
/// the control horizon (Section III, Algorithm 1), for any Machine x Converter. The primary
/// template is the generic search (generic_search.hpp); the LIM on the two-level inverter has
/// a specialisation that shares node work between candidates and runs the last free input in
/// SIMD lanes (lim_two_level_search.hpp), bit for bit the same decisions and costs. Both share
/// the incumbent, the node budget and eq (14) (search_incumbent.hpp).
///
/// What a search offers the controller (enmpc.hpp):
///  - configure(params, machine, converter) -> Error;
///  - solve(x0, s0, E0, u(k-1), w, load, seed, node budget) -> SearchOutcome;
///  - score(x0, s0, E0, u(k-1), w, load, sequence) -> SequenceScore, the search's own
///    prediction and objective of one sequence (the infeasibility policy scans with it);
///  - exhaustive_nodes(): prediction steps of a from-scratch enumeration.

#include <type_traits>

#include "enmpc/control/generic_search.hpp"
#include "enmpc/control/lim_two_level_search.hpp"
#include "enmpc/inverter/converter.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/lim_machine.hpp"
#include "enmpc/model/machine.hpp"

namespace enmpc {

/// Any machine on any converter: the generic exact search.
template <Machine M, Converter C>
requires std::is_same_v<typename M::Scalar, typename C::Scalar>
class EnmpcSearch : public GenericSearch<M, C> {
};

/// The paper's LIM on the two-level inverter: the fast path.
template <typename Scalar>
class EnmpcSearch<LimMachine<Scalar>, TwoLevelConverter<Scalar>>
    : public LimTwoLevelSearch<Scalar> {};

}  // namespace enmpc
