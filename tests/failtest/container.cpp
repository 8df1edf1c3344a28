// A body type where the scene expects its container (the spelling from
// before containers were a policy) is refused with a sentence naming them.
#include <tellin/body/compound.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/scene/scene.hpp>

using body = tellin::body::compound_body<tellin::body::part<tellin::body::plate, tellin::body::fixed_motion>>;
#ifdef TELLIN_FAILTEST_ERROR
using bed = tellin::scene<tellin::contact_model<tellin::plugins::hertz_viscoelastic>, tellin::integrate::velocity_verlet,
                          tellin::field::gravity, body>;
#else
using bed = tellin::scene<tellin::contact_model<tellin::plugins::hertz_viscoelastic>, tellin::integrate::velocity_verlet,
                          tellin::field::gravity, tellin::boundary::box<>, body>;
#endif
static_assert(sizeof(bed) > 0);
int main() {}
