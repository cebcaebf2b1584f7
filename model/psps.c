/* placeholder: being written (PSP placement) */
