//! The source layer of reading: documents as files. `document` finds a Markdown file's
//! displays, `latex` a LaTeX file's (through `macros` and `\input`), `claims` splits a
//! display into claims and steps; `origin` maps the text read back to the author's files,
//! and `splice` carries a correction back through it; `manifest` lists a repository's
//! documents and their notation. It imports `read::math` (a display is lexed, its premise and
//! sections named by the notation); `math` never imports it. The floors above `read` may
//! import both.

pub mod claims;
pub mod document;
pub mod latex;
pub mod macros;
pub mod manifest;
pub mod origin;
pub mod splice;
