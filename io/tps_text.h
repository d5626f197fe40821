// Reader of total-station readings in plain text (docs/formats.md):
//   # station  time_s   hz_gon      v_gon      face
//   TOP        35.20    62.56123    100.0012   1
// Whitespace-separated; '#' starts a comment; v_gon (default 100 gon) and
// face (default 1) optional. Face-II readings are reduced to face I
// (docs/conventions.md): Hz_I = Hz_II - 200 gon (wrapped to [0, 400)), V_I = 400 gon -
// V_II. A face that contradicts the zenith angle (face 1 with V > 200 gon
// or face 2 with V < 200 gon) is refused: it would silently turn the
// reading by 200 gon.
#ifndef AZT_IO_TPS_TEXT_H_
#define AZT_IO_TPS_TEXT_H_

#include <set>
#include <string>
#include <vector>

#include "io/tps_reading.h"

namespace azt {

// Throws InputError (file, line, column) for a bad number, a face other
// than 1 or 2, Hz outside [0, 400) gon, V outside (0, 400) gon, a wrong
// number of fields or a time that is not a finite number. The message names
// a decimal comma, a letter among digits, comma or semicolon separators and
// an uncommented header line as such. A UTF-8 byte order mark is ignored.
// skip_lines: 1-based lines the campaign excludes (file:line); they are not
// parsed at all (they may be malformed). Each must hold something other than
// blanks and comments, else InputError (it names no reading).
std::vector<TpsReading> ReadTpsText(const std::string& path,
                                    const std::set<int>& skip_lines = {});

// Shared by the TPS readers: checks raw face-as-read angles (gon) and
// reduces them to face I into *r. On failure returns false with a message.
bool ReduceToFaceOne(double hz_gon, double v_gon, int face, TpsReading* r,
                     std::string* error);

}  // namespace azt

#endif  // AZT_IO_TPS_TEXT_H_
