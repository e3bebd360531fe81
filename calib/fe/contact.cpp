// Node-to-surface penalty contact (formulations.md 7.1-7.4): work in progress, see contact.hpp.
