/**
 * @file kdl_chain.hpp
 * @brief A scenario's arm as an Orocos KDL chain: the independent
 *        implementation model/ is checked against (tests/model) and timed
 *        against (firas-bench kernels). C++ only; links firas_kdl.
 *
 * Segments: 0 the base (fixed, sc.base); then per joint i a fixed segment
 * (its origin) and a moving one (the joint and its link, with the link's
 * mass, centre of mass and inertia); last the tool point (fixed). So link
 * i's frame is the end of segment 2 i + 2: KDL's segmentNr 2 i + 3.
 */
#ifndef FIRAS_KDL_CHAIN_HPP
#define FIRAS_KDL_CHAIN_HPP

#include <kdl/chain.hpp>

extern "C" {
#include "firas/scenario.h"
}

namespace firas {

/** The KDL segment count (segmentNr) whose end is link i's frame. */
inline int kdl_link_segment(int link) { return 2 * link + 3; }

/** sc's arm as a KDL chain (sc is read only during the call; allocates
 *  the chain's segments, owned by the returned value). */
KDL::Chain kdl_chain(const firas_scenario_t &sc);

} // namespace firas

#endif
