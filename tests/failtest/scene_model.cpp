// A scene takes a contact model, not a bare contact law.
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/scene/scene.hpp>

#ifdef TELLIN_FAILTEST_ERROR
using model = tellin::plugins::hertz_viscoelastic;
#else
using model = tellin::contact_model<tellin::plugins::hertz_viscoelastic>;
#endif
using bed = tellin::scene<model>;
static_assert(sizeof(bed) > 0);
int main() {}
