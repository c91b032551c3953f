/*---------------------------------------------------------------------------*\
Description
    Strict dictionaries: a coupling dictionary may hold only the keys its
    reader knows, so that a typo is an error and not a silently ignored
    setting.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_dictionaryKeys_H
#define cfdDem_dictionaryKeys_H

#include "dictionary.H"
#include "wordList.H"

namespace Foam
{
namespace cfdDem
{

//- Fatal error if dict holds a key outside allowed
inline void checkKeys(const dictionary& dict, const wordList& allowed)
{
    for (const word& key : dict.toc())
    {
        if (!allowed.found(key))
        {
            FatalIOErrorInFunction(dict)
                << "Unknown key '" << key << "' in dictionary "
                << dict.name() << nl
                << "    allowed keys: " << allowed
                << exit(FatalIOError);
        }
    }
}

} // End namespace cfdDem
} // End namespace Foam

#endif
