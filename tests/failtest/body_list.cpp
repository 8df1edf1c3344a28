// Something that is not a compound body in a scene's body list is refused.
#include <tellin/body/compound.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/scene/scene.hpp>

using plate_part = tellin::body::part<tellin::body::plate, tellin::body::fixed_motion>;
#ifdef TELLIN_FAILTEST_ERROR
using body = plate_part;  // a part, not a body made of parts
#else
using body = tellin::body::compound_body<plate_part>;
#endif
using bed = tellin::scene<tellin::contact_model<tellin::plugins::hertz_viscoelastic>, tellin::integrate::velocity_verlet,
                          tellin::field::gravity, tellin::boundary::planes, body>;
static_assert(sizeof(bed) > 0);
int main() {}
