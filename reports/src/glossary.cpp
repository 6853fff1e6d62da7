// The glossary of the symbols and columns the run sections use, once per page (report_parts.hpp).
#include "report_parts.hpp"

namespace certnav::report_parts {

std::string glossary() {
  return R"(<section><h2>Glossary</h2><table>
<tr><th>&rho;</th><td>the funnel's half-width [m]: during an escape every robot stays within |x_i &minus; x_d,i|<sub>&infin;</sub> &lt; &rho; of its reference (the timed certified path, or its station); &rho; = &tau;/&radic;2 (DESIGN 1.4)</td></tr>
<tr><th>&tau;</th><td>the tube's clearance margin [m] (MinClearance): the certificate proves every robot's disc grown by &tau; clear of the obstacles and of the other robots' grown discs along the path</td></tr>
<tr><th>&sigma;&#771;</th><td>the least clearance between robots' discs the field guarantees (barrier term, DESIGN 1.1); the funnel needs 2&tau; &lt; &sigma;&#771;</td></tr>
<tr><th>&sigma;&#771;<sub>o</sub></th><td>the same for a robot and the obstacle discs of the cover; the funnel needs &tau; &lt; &sigma;&#771;<sub>o</sub></td></tr>
<tr><th>V(t)</th><td>the field's Lyapunov function (DESIGN 1.2); its bound is V(t<sub>a</sub>) plus the integral of its rate bound since the phase began</td></tr>
<tr><th>d<sub>ij</sub>, d<sub>ik</sub></th><td>barrier margins between robots i, j and between robot i and cover disc k; they must stay &gt; 0</td></tr>
<tr><th>clearance</th><td>exact distance between a robot's disc and the real obstacles (or another robot's disc) [m]</td></tr>
<tr><th>events: t</th><td>simulated time of the event [s]</td></tr>
<tr><th>events: type</th><td>what happened: arrival, deadlock, escape start and end, a monitor's finding (lyapunov_violation, funnel_violation, disturbance_bound, clearance findings), planning budget, integrator failure</td></tr>
<tr><th>events: robots</th><td>the robots concerned, numbered as in the figures (0 is the scene's first robot)</td></tr>
<tr><th>events: size</th><td>the event's magnitude in its own unit (e.g. a clearance in m, an excess of V)</td></tr>
<tr><th>events: detail</th><td>free text: the witness or the reason</td></tr>
</table></section>
)";
}

}  // namespace certnav::report_parts
