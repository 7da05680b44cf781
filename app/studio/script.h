// Editor scripts (`styleerd-studio --script FILE`): the real editor driven line by line, for
// tests under Xvfb and for batch work. One command per line, '#' starts a comment:
//
//   open PATH               load a motion file (waits until loaded)
//   drop PATH               as if the file were dropped onto the window (the drop callback's
//                           path; several drops in a row open in order)
//   demo                    load the built-in demo walk
//   input-style NAME        style of the input clip     content NAME   its content
//   style NAME              target style A              style-b NAME|none
//   alpha X                 intensity in [0, 1]         mix X          share of style B
//   curve-key SECONDS X     add an alpha key (turns the curve on)   curve off
//   online on|off           stream frame by frame while playing
//   foot-lock on|off        hold planted feet (the Style panel's "Foot lock")
//   pace on|off             the root at the stylized legs' pace ("Pace from the stride")
//   smooth on|off           the 1-euro filter on the output ("Smooth")
//   input-detail full|fade|off  what the output keeps of the input's own detail ("Input detail")
//   via-neutral on|off      a styled input to another style through neutral ("Style to style
//                           through neutral")
//   own-stance on|off       the foot lock lets go where the stylized foot lifts ("Lock to the
//                           stylized stance")
//   feet-follow on|off      planted feet follow the input's feet ("Feet follow the input's")
//   overlay on|off          follow on|off               loop on|off     speed X
//   display mesh|mesh+bones|bones   how characters are drawn (a mesh where the file has one)
//   reference-folder PATH   reference PATH (a clip for the Reference viewport)
//   seek FRAME              play N                      (N clip frames, one per rendered frame)
//   wait                    until background work (load, stylize, export) is done
//   screenshot PATH.png     the whole window
//   export PATH             the stylized clip on its source skeleton (.bvh, .gltf, .glb)
//   take N|NAME             make a take of the clip bin current (N from 1, or its name)
//   remove-take             take the current take out of the bin
//   mirror-take             add the current take mirrored left for right (Edit > Mirror take)
//   export-all DIR          every take with its own settings into DIR (waits until written)
//   export-frames DIR png|exr [N]   frames of the viewports as images in DIR (all, or the
//                           first N)
//   export-range FIRST LAST frames the next export-frames writes (LAST -1: the clip's last)
//   export-view all|input|stylized|reference   the viewports it shows
//   export-cancel-at X [PATH.png]   cancel the next export (export, export-all, export-frames)
//                           once its progress bar reaches X (0 to below 1), as Esc does, with
//                           a screenshot of that frame; the export command waits as before.
//                           `export`, whose write may end within a frame, is cancelled by its
//                           writer's own report at X instead (no screenshot)
//   measure-fps N           render N frames as fast as possible and print the rate
//   window W H              resize the window (pixels; the screenshots' size follows)
//   show browser|export|log|mapping|teach   open a window (for screenshots of the panels)
//   map-joint MODEL SOURCE  drive model joint MODEL by source joint SOURCE (the rest of the
//                           line), or 'synthesize' it; a refused assignment keeps the mapping
//                           and counts as a failure
//   map-load PATH           map-save PATH   a joint map file as the take's map / the mapping
//   map-reset               the automatic mapping (and forget the rig's)   map-forget
//   teach NAME              Style > Teach new style with the bin's takes that have files, named
//                           NAME, and press Teach (runs in the background; a refusal counts as a
//                           failure); before it, the dialog's fields:
//   teach-steps N           teach-neutral-takes N (0: the command's default)
//   teach-neutral PATH      teach-output PATH (default: beside the model)
//   teach-wait-step N       until the running teach reached step N (or ended)
//   teach-stop              stop it keeping the best so far   teach-cancel   stop, keep nothing
//                           (`wait` waits for a teach to end and its model to load)
//   undo / redo             as Ctrl+Z / Ctrl+Shift+Z
//   quit
//
// Commands that take a path use the rest of the line, so paths may contain spaces.
#pragma once

#include <string>
#include <vector>

#include "core/motion/result.h"

namespace styleerd::studio {

struct ScriptCommand {
  std::string verb;
  std::vector<std::string> args;
  int line = 0;                   // 1-based, for messages
  double number(size_t i) const;  // args[i] as a number (validated by parse_script)
};

// Checks every line before anything runs: unknown commands, missing or extra arguments and
// bad numbers are errors "name:line: problem".
Result<std::vector<ScriptCommand>> parse_script(const std::string& text, const std::string& name);
Result<std::vector<ScriptCommand>> load_script(const std::string& path);

}  // namespace styleerd::studio
