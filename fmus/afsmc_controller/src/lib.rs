//! Placeholder until the controller adapter lands.
#![allow(non_snake_case)]
