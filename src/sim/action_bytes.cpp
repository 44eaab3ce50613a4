// The byte layout of an Action, in its own file so that the wire fuzz target can link it
// without the rest of the simulation.

#include "kumite/sim/action.h"

namespace kumite {

void writeAction(ByteWriter& w, const Action& a) {
  for (std::int16_t t : a.target) w.i16(t);
  w.i16(a.rail);
  w.i16(a.crouch);
}

Action readAction(ByteReader& r) {
  Action a;
  for (auto& t : a.target) t = r.i16();
  a.rail = r.i16();
  a.crouch = r.i16();
  return a;
}

}  // namespace kumite
