// A contact model whose law is not a ContactLaw (here, a friction law in the
// law's place) is refused with a sentence naming the role.
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>
#include <tellin/scene/scene.hpp>

#ifdef TELLIN_FAILTEST_ERROR
using law = tellin::plugins::mindlin_coulomb;
#else
using law = tellin::plugins::hertz_viscoelastic;
#endif
using model = tellin::contact_model<law, tellin::plugins::mindlin_coulomb>;
static_assert(sizeof(model) > 0);
int main() {}
