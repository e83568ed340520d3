//! physcam viewer
