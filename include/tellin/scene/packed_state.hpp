#pragma once
// Where a scene's particle state lives during a run, as one state with named
// transitions (the scene's step calls them in this order).
//
// The packed rows (scene/packed_rows.hpp) are the contact kernels' copy of
// x, v and w. Written by the opening kick-drift while those values are in
// registers, they make the separate packing pass unnecessary (rows_current).
// Within a run, each step after the first reads and writes x, v and w of the
// owned particles in the rows alone (holds_state), and the store's copy lags
// (store_lags) until something that reads the store syncs it: the pass moves
// 72 bytes per particle less through memory. A pair pass may also do the
// next step's kick-drift tile by tile (integrating_ahead; then
// integrated_ahead for that step's opening).
//
//   kick_drift_done     after the opening kick-drift (packed or not)
//   evaluation_started  the rows were used for this evaluation
//   pair_pass_done      after the pair pass (it may have integrated ahead)
//   closing_kick_done   after the closing half kick in the store
//   reordered           particles sorted, added or removed (rebuild)
//   store_synced        the store's x, v, w copied back from the rows
#include <cstddef>

namespace tellin {

class packed_state {
public:
    /// The rows hold this evaluation's x, v, w: the packing pass can be skipped.
    [[nodiscard]] bool rows_current() const { return rows_current_; }
    /// ... and they are the current state, which the next fused step reads there.
    [[nodiscard]] bool holds_state() const { return holds_state_; }
    /// The store's x, v, w are behind the rows.
    [[nodiscard]] bool store_lags() const { return store_lags_; }
    /// This pair pass integrates the next step ahead.
    [[nodiscard]] bool integrating_ahead() const { return integrating_ahead_; }
    /// The last pair pass did this step's kick-drift already.
    [[nodiscard]] bool integrated_ahead() const { return integrated_ahead_; }

    void kick_drift_done(bool packed, bool from_rows, bool rows_can_hold_state) {
        rows_current_ = packed;
        store_lags_ = store_lags_ || from_rows;
        holds_state_ = packed && rows_can_hold_state;
    }
    /// This step's kick-drift was done ahead: consumed; whether a particle moved more than skin/2.
    bool take_integrated_ahead() {
        integrated_ahead_ = false;
        return moved_ahead_;
    }
    void pair_pass_starts(bool integrate_ahead) { integrating_ahead_ = integrate_ahead; }
    void evaluation_started() { rows_current_ = false; }  // the rows are valid for this evaluation only
    void moved_while_ahead(bool moved) { moved_ahead_ = moved; }
    void pair_pass_done() {
        if (!integrating_ahead_) return;
        integrating_ahead_ = false;
        integrated_ahead_ = true;
        rows_current_ = true;  // the rows hold the next step's values
        store_lags_ = true;
    }
    void closing_kick_done() { holds_state_ = false; }  // it changed v in the store only
    void reordered() { rows_current_ = holds_state_ = false; }
    void store_synced() { store_lags_ = false; }

private:
    bool rows_current_ = false;
    bool holds_state_ = false;
    bool store_lags_ = false;
    bool integrating_ahead_ = false;
    bool integrated_ahead_ = false;
    bool moved_ahead_ = false;  // some particle the pass integrated ahead moved more than skin/2
};

}  // namespace tellin
